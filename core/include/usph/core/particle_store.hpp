// Structure-of-arrays particle storage with a channel registry.
//
// Every per-particle quantity, built-in or declared by a plugin, is a Channel. Storage is component-major
// (component c of element e at data[c * elements + e]) so each component is one contiguous array. Ragged channels
// hold a variable number of elements per particle in CSR form. permute() applies one sort permutation to every
// channel and remaps particle-index channels, so plugins never re-sort anything.
//
// Thread-safety: not thread-safe for mutation; concurrent reads of channel data are fine.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "usph/abi.h"
#include "usph/core/scratch_arena.hpp"

namespace usph::core {

enum class ChannelType : uint32_t {
  real = USPH_CHANNEL_REAL,
  int32 = USPH_CHANNEL_INT32,
  particle_index = USPH_CHANNEL_PARTICLE_INDEX,
  int64 = 100,  // host-only (global ids)
};

const char* to_string(ChannelType t);

struct ChannelSpec {
  std::string name;
  std::string doc;
  std::string unit;
  ChannelType type = ChannelType::real;
  uint32_t components = 1;
  bool persistent = true;
  bool ragged = false;
  bool output = true;
  double default_value = 0.0;
};

class Channel {
 public:
  explicit Channel(ChannelSpec spec) : spec_(std::move(spec)) {}

  const ChannelSpec& spec() const { return spec_; }
  // Number of elements: the particle count for flat channels, the total ragged length otherwise.
  int64_t elements() const { return elements_; }
  void* data();
  const void* data() const { return const_cast<Channel*>(this)->data(); }
  // Ragged: particle i owns elements [offsets()[i], offsets()[i+1]).
  const std::vector<int32_t>& offsets() const { return offsets_; }

  double* reals(uint32_t component = 0) { return reals_.data() + component * elements_; }
  const double* reals(uint32_t component = 0) const { return reals_.data() + component * elements_; }
  int32_t* ints(uint32_t component = 0) { return ints_.data() + component * elements_; }
  const int32_t* ints(uint32_t component = 0) const { return ints_.data() + component * elements_; }
  int64_t* longs(uint32_t component = 0) { return longs_.data() + component * elements_; }
  const int64_t* longs(uint32_t component = 0) const { return longs_.data() + component * elements_; }

  // Flat channels: resize to n particles, new ones at the default value.
  void resize_flat(int64_t n);
  // Ragged channels: give particle i counts[i] elements (all at the default), n = counts.size().
  void resize_ragged(std::span<const int32_t> counts);
  // Ragged channels: grow to n particles, the new ones with no elements.
  void extend_ragged(int64_t particles);
  // Ragged channels with no elements for n particles.
  void reset_ragged(int64_t particles);

  // Bytes per element of one component (8 for real and int64, 4 for the int32 types).
  size_t element_bytes() const;
  // Replaces the contents with `elements` elements per component from `data` (component-major, as data() lays
  // them out; elements * components * element_bytes() bytes) and, for ragged channels, their offsets. The caller
  // has checked the lengths (a checkpoint's loader).
  void assign(int64_t elements, std::vector<int32_t> offsets, const void* data);

  // Gather buffers that every channel of a store shares: one component of one channel at a time, so a store's
  // permutation needs one component's worth beside its data, not a second copy of every channel. `lent`, when
  // set, is one untyped buffer of `lent_bytes` (64-byte aligned) that serves every type in place of the vectors.
  struct PermuteScratch {
    std::vector<double> reals;
    std::vector<int32_t> ints;
    std::vector<int64_t> longs;
    std::vector<int32_t> offsets;
    std::byte* lent = nullptr;
    size_t lent_bytes = 0;
    // Room for n elements of T: the lent buffer when it holds them, else `own` grown to n.
    template <class T>
    T* room(std::vector<T>& own, int64_t n) {
      if (lent && lent_bytes >= size_t(n) * sizeof(T)) return reinterpret_cast<T*>(lent);
      own.resize(size_t(n));
      return own.data();
    }
  };
  // new_to_old[i] is the old index of the particle that becomes i; old_to_new its inverse. The data stay where
  // they are (each component is gathered into the scratch and copied back), so pointers to them stay valid.
  // moved: the places i with new_to_old[i] != i, ascending, when a flat channel should move only those (empty:
  // every place). Ragged channels move whole.
  void permute(std::span<const int32_t> new_to_old, std::span<const int32_t> old_to_new, PermuteScratch& scratch,
               std::span<const int32_t> moved = {});

 private:
  template <class T>
  void permute_flat(std::vector<T>& v, std::span<const int32_t> new_to_old, std::span<const int32_t> moved, T* tmp);
  template <class T>
  void permute_ragged(std::vector<T>& v, std::span<const int32_t> new_to_old,
                      const std::vector<int32_t>& new_offsets, T* tmp);
  void remap_indices(std::span<const int32_t> old_to_new);

  ChannelSpec spec_;
  int64_t elements_ = 0;
  std::vector<double> reals_;
  std::vector<int32_t> ints_;
  std::vector<int64_t> longs_;
  std::vector<int32_t> offsets_;
};

using ChannelId = int32_t;

// The host's built-in channels, which a behavior reads and writes through usph_pass_context and may not
// redeclare: position, velocity, acceleration, mass, density, pressure, rest_density, set_index, global_id, pinned.
const std::vector<std::string>& builtin_channel_names();
// Why `name` cannot be a behavior's own channel ("" when it can): a built-in, or a dotted name the host makes
// for blended weights and properties (weight.fluid, fluid.viscosity).
std::string reserved_channel_reason(const std::string& name);

class ParticleStore {
 public:
  ParticleStore();

  // Registers a channel, or returns the existing one of that name when type and shape agree.
  // Throws std::invalid_argument naming both declarations when they conflict.
  ChannelId add_channel(const ChannelSpec& spec);
  std::optional<ChannelId> find(const std::string& name) const;
  Channel& channel(ChannelId id) { return channels_[size_t(id)]; }
  const Channel& channel(ChannelId id) const { return channels_[size_t(id)]; }
  int32_t channel_count() const { return int32_t(channels_.size()); }

  int32_t size() const { return size_; }
  // Appends n particles with every flat channel at its default and ragged channels empty.
  int32_t append(int32_t n);
  void permute(std::span<const int32_t> new_to_old);
  // A permutation's scratch (the inverse permutation, one component's gather buffer) comes from `arena` (which must
  // outlive the store) instead of the store's own.
  void share_scratch(ScratchArena* arena) { shared_scratch_ = arena; }

  // Built-in channels.
  ChannelId position, velocity, acceleration, mass, density, pressure, rest_density, set_index, global_id, pinned;

  double* x(int axis) { return channel(position).reals(uint32_t(axis)); }
  double* v(int axis) { return channel(velocity).reals(uint32_t(axis)); }
  double* a(int axis) { return channel(acceleration).reals(uint32_t(axis)); }
  const double* x(int axis) const { return channel(position).reals(uint32_t(axis)); }
  const double* v(int axis) const { return channel(velocity).reals(uint32_t(axis)); }
  int32_t* sets() { return channel(set_index).ints(); }
  const int32_t* sets() const { return channel(set_index).ints(); }
  int64_t* ids() { return channel(global_id).longs(); }
  const int64_t* ids() const { return channel(global_id).longs(); }
  int32_t* pins() { return channel(pinned).ints(); }
  const int32_t* pins() const { return channel(pinned).ints(); }

 private:
  std::vector<Channel> channels_;
  int32_t size_ = 0;
  ScratchArena own_scratch_;
  ScratchArena* shared_scratch_ = nullptr;
  ScratchArena& scratch() { return shared_scratch_ ? *shared_scratch_ : own_scratch_; }
  Channel::PermuteScratch permute_scratch_;  // reused: a steady-state permute allocates nothing
  std::vector<Channel::PermuteScratch> thread_scratch_;  // a small store's permute: one per thread
  std::vector<size_t> moving_;                           // the channels a permute moves
};

}  // namespace usph::core
