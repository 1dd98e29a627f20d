#include "usph/core/particle_store.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace usph::core {

const char* to_string(ChannelType t) {
  switch (t) {
    case ChannelType::real: return "real";
    case ChannelType::int32: return "int32";
    case ChannelType::particle_index: return "particle_index";
    case ChannelType::int64: return "int64";
  }
  return "?";
}

namespace {
// A chunk of at least this many elements: a parallel_for costs a few µs of hand-over on 2 cores, which a 6,000-particle
// store's per-component gathers (a few µs each) do not repay.
constexpr int64_t parallel_grain = 16384;

template <class T>
void fill_default(std::vector<T>& v, int64_t old_elements, int64_t new_elements, uint32_t components,
                  T value) {
  // Re-lay component-major storage for the new element count; new elements take the default.
  std::vector<T> next(size_t(new_elements) * components, value);
  const int64_t keep = std::min(old_elements, new_elements);
  for (uint32_t c = 0; c < components; ++c)
    std::copy_n(v.begin() + c * old_elements, keep, next.begin() + c * new_elements);
  v.swap(next);
}
}  // namespace

void* Channel::data() {
  switch (spec_.type) {
    case ChannelType::real: return reals_.data();
    case ChannelType::int32:
    case ChannelType::particle_index: return ints_.data();
    case ChannelType::int64: return longs_.data();
  }
  return nullptr;
}

size_t Channel::element_bytes() const {
  return spec_.type == ChannelType::int32 || spec_.type == ChannelType::particle_index ? sizeof(int32_t) : 8;
}

void Channel::assign(int64_t elements, std::vector<int32_t> offsets, const void* data) {
  const size_t values = size_t(elements) * spec_.components;
  switch (spec_.type) {
    case ChannelType::real: reals_.resize(values); break;
    case ChannelType::int32:
    case ChannelType::particle_index: ints_.resize(values); break;
    case ChannelType::int64: longs_.resize(values); break;
  }
  elements_ = elements;
  if (values > 0) std::memcpy(this->data(), data, values * element_bytes());
  if (spec_.ragged) offsets_ = std::move(offsets);
}

void Channel::resize_flat(int64_t n) {
  const uint32_t comps = spec_.components;
  switch (spec_.type) {
    case ChannelType::real: fill_default(reals_, elements_, n, comps, spec_.default_value); break;
    case ChannelType::int32:
    case ChannelType::particle_index:
      fill_default(ints_, elements_, n, comps, int32_t(std::llround(spec_.default_value)));
      break;
    case ChannelType::int64: fill_default(longs_, elements_, n, comps, int64_t(std::llround(spec_.default_value))); break;
  }
  elements_ = n;
}

void Channel::reset_ragged(int64_t particles) {
  offsets_.assign(size_t(particles) + 1, 0);
  reals_.clear();
  ints_.clear();
  longs_.clear();
  elements_ = 0;
}

void Channel::extend_ragged(int64_t particles) {
  // New particles own no elements: repeat the last offset.
  offsets_.resize(size_t(particles) + 1, offsets_.empty() ? 0 : offsets_.back());
}

void Channel::resize_ragged(std::span<const int32_t> counts) {
  offsets_.assign(counts.size() + 1, 0);
  for (size_t i = 0; i < counts.size(); ++i) {
    if (counts[i] < 0) throw std::invalid_argument("ragged channel '" + spec_.name + "': negative count");
    offsets_[i + 1] = offsets_[i] + counts[i];
  }
  const int64_t total = offsets_.back();
  reals_.clear();
  ints_.clear();
  longs_.clear();
  elements_ = 0;
  resize_flat(total);
}

namespace {
// f over [0, n) in chunks of at least `grain`; inline when one chunk holds it all, since even an unsplit
// parallel_for enters the arena and wakes the workers.
template <class F>
void for_chunks(int64_t n, int64_t grain, const F& f) {
  if (n <= grain) {
    f(tbb::blocked_range<int64_t>(0, n, grain));
    return;
  }
  tbb::parallel_for(tbb::blocked_range<int64_t>(0, n, grain), f);
}

template <class T>
void parallel_copy(const T* from, int64_t n, T* to) {
  for_chunks(n, parallel_grain, [&](const tbb::blocked_range<int64_t>& r) {
    std::copy(from + r.begin(), from + r.end(), to + r.begin());
  });
}
}  // namespace

template <class T>
void Channel::permute_flat(std::vector<T>& v, std::span<const int32_t> new_to_old, std::span<const int32_t> moved,
                           T* tmp) {
  const int64_t n = elements_;
  for (uint32_t c = 0; c < spec_.components; ++c) {
    T* column = v.data() + c * n;
    if (!moved.empty()) {
      // Only the places whose particle changes: the set is closed under the permutation (a bijection), so every
      // value gathered comes from another place of it.
      const int64_t m = int64_t(moved.size());
      for_chunks(m, parallel_grain, [&](const tbb::blocked_range<int64_t>& r) {
        for (int64_t k = r.begin(); k < r.end(); ++k) tmp[k] = column[new_to_old[size_t(moved[size_t(k)])]];
      });
      for_chunks(m, parallel_grain, [&](const tbb::blocked_range<int64_t>& r) {
        for (int64_t k = r.begin(); k < r.end(); ++k) column[moved[size_t(k)]] = tmp[k];
      });
      continue;
    }
    for_chunks(n, parallel_grain, [&](const tbb::blocked_range<int64_t>& r) {
      for (int64_t i = r.begin(); i < r.end(); ++i) tmp[i] = column[new_to_old[size_t(i)]];
    });
    parallel_copy(tmp, n, column);
  }
}

template <class T>
void Channel::permute_ragged(std::vector<T>& v, std::span<const int32_t> new_to_old,
                             const std::vector<int32_t>& new_offsets, T* tmp) {
  const int64_t n = elements_;
  const int64_t particles = int64_t(new_to_old.size());
  for (uint32_t c = 0; c < spec_.components; ++c) {
    T* column = v.data() + c * n;
    for_chunks(particles, parallel_grain / 8, [&](const tbb::blocked_range<int64_t>& r) {
      for (int64_t i = r.begin(); i < r.end(); ++i) {
        const int32_t o = new_to_old[size_t(i)];
        std::copy(column + offsets_[size_t(o)], column + offsets_[size_t(o) + 1], tmp + new_offsets[size_t(i)]);
      }
    });
    parallel_copy(tmp, n, column);
  }
}

void Channel::remap_indices(std::span<const int32_t> old_to_new) {
  int32_t* p = ints_.data();
  const int64_t total = int64_t(ints_.size());
  const int64_t limit = int64_t(old_to_new.size());
  for_chunks(total, parallel_grain, [&](const tbb::blocked_range<int64_t>& r) {
    for (int64_t e = r.begin(); e < r.end(); ++e)
      if (p[e] >= 0 && p[e] < limit) p[e] = old_to_new[size_t(p[e])];
  });
}

void Channel::permute(std::span<const int32_t> new_to_old, std::span<const int32_t> old_to_new,
                      PermuteScratch& scratch, std::span<const int32_t> moved) {
  if (spec_.ragged) {
    std::vector<int32_t>& next = scratch.offsets;
    next.assign(new_to_old.size() + 1, 0);
    for (size_t i = 0; i < new_to_old.size(); ++i) {
      const int32_t o = new_to_old[i];
      next[i + 1] = next[i] + (offsets_[size_t(o) + 1] - offsets_[size_t(o)]);
    }
    switch (spec_.type) {
      case ChannelType::real: permute_ragged(reals_, new_to_old, next, scratch.room(scratch.reals, elements_)); break;
      case ChannelType::int32:
      case ChannelType::particle_index:
        permute_ragged(ints_, new_to_old, next, scratch.room(scratch.ints, elements_));
        break;
      case ChannelType::int64: permute_ragged(longs_, new_to_old, next, scratch.room(scratch.longs, elements_)); break;
    }
    offsets_.swap(next);
  } else {
    const int64_t tmp = moved.empty() ? elements_ : int64_t(moved.size());
    switch (spec_.type) {
      case ChannelType::real: permute_flat(reals_, new_to_old, moved, scratch.room(scratch.reals, tmp)); break;
      case ChannelType::int32:
      case ChannelType::particle_index: permute_flat(ints_, new_to_old, moved, scratch.room(scratch.ints, tmp)); break;
      case ChannelType::int64: permute_flat(longs_, new_to_old, moved, scratch.room(scratch.longs, tmp)); break;
    }
  }
  if (spec_.type == ChannelType::particle_index) remap_indices(old_to_new);
}

const std::vector<std::string>& builtin_channel_names() {
  static const std::vector<std::string> names = {"position", "velocity", "acceleration", "mass",     "density",
                                                 "pressure", "rest_density", "set_index",  "global_id", "pinned"};
  return names;
}

std::string reserved_channel_reason(const std::string& name) {
  const auto& b = builtin_channel_names();
  if (std::find(b.begin(), b.end(), name) != b.end()) {
    std::string list;
    for (const auto& n : b) list += (list.empty() ? "" : ", ") + n;
    return "'" + name + "' is a built-in channel of the host (" + list +
           "), which a behavior reads and writes through usph_pass_context; give the behavior's own channel a name "
           "of its own (prefix it with the behavior id)";
  }
  if (name.find('.') != std::string::npos)
    return "'" + name + "' contains '.', which is reserved for the channels the host makes (weight.BEHAVIOR, "
           "BEHAVIOR.PROPERTY); use a C identifier";
  return "";
}

ParticleStore::ParticleStore() {
  auto builtin = [&](const char* name, const char* doc, const char* unit, ChannelType type, uint32_t comps,
                     double def = 0.0, bool persistent = true) {
    ChannelSpec s;
    s.name = name;
    s.doc = doc;
    s.unit = unit;
    s.type = type;
    s.components = comps;
    s.default_value = def;
    s.persistent = persistent;
    return add_channel(s);
  };
  position = builtin("position", "particle position", "m", ChannelType::real, 3);
  velocity = builtin("velocity", "particle velocity", "m/s", ChannelType::real, 3);
  acceleration = builtin("acceleration", "blended acceleration of the last step (scratch: recomputed every step)",
                         "m/s^2", ChannelType::real, 3, 0.0, false);
  mass = builtin("mass", "particle mass", "kg", ChannelType::real, 1);
  density = builtin("density", "density from the last density pass (0 where none ran)", "kg/m^3", ChannelType::real, 1);
  pressure = builtin("pressure", "pressure from the last state pass", "Pa", ChannelType::real, 1);
  rest_density = builtin("rest_density", "rest density blended from the behaviors (NaN where none has one)",
                         "kg/m^3", ChannelType::real, 1, std::nan(""));
  set_index = builtin("set_index", "index of the particle's set in the scene", "1", ChannelType::int32, 1);
  global_id = builtin("global_id", "stable particle id, unchanged by sorting", "1", ChannelType::int64, 1);
  pinned = builtin("pinned", "1: the host keeps the particle in place (zero velocity) yet it takes part in every pair sum",
                   "1", ChannelType::int32, 1);
}

ChannelId ParticleStore::add_channel(const ChannelSpec& spec) {
  if (auto existing = find(spec.name)) {
    const ChannelSpec& e = channel(*existing).spec();
    if (e.type != spec.type || e.components != spec.components || e.ragged != spec.ragged)
      throw std::invalid_argument("channel '" + spec.name + "' is declared twice with different shapes: " +
                                  to_string(e.type) + " x" + std::to_string(e.components) +
                                  (e.ragged ? " ragged" : "") + " and " + to_string(spec.type) + " x" +
                                  std::to_string(spec.components) + (spec.ragged ? " ragged" : ""));
    return *existing;
  }
  if (spec.components < 1 || spec.components > 9)
    throw std::invalid_argument("channel '" + spec.name + "': components must be 1..9, got " +
                                std::to_string(spec.components));
  channels_.emplace_back(spec);
  Channel& c = channels_.back();
  if (spec.ragged)
    c.reset_ragged(size_);
  else
    c.resize_flat(size_);
  return ChannelId(channels_.size() - 1);
}

std::optional<ChannelId> ParticleStore::find(const std::string& name) const {
  for (size_t i = 0; i < channels_.size(); ++i)
    if (channels_[i].spec().name == name) return ChannelId(i);
  return std::nullopt;
}

int32_t ParticleStore::append(int32_t n) {
  const int32_t first = size_;
  size_ += n;
  for (Channel& c : channels_) {
    if (c.spec().ragged) {
      c.extend_ragged(size_);
    } else {
      c.resize_flat(size_);
    }
  }
  return first;
}

void ParticleStore::permute(std::span<const int32_t> new_to_old) {
  if (int32_t(new_to_old.size()) != size_) throw std::invalid_argument("permutation size mismatch");
  // Scratch channels are recomputed every step: their stale contents need not follow the particles.
  moving_.clear();
  for (size_t k = 0; k < channels_.size(); ++k)
    if (channels_[k].spec().persistent || channels_[k].spec().ragged) moving_.push_back(k);
  // One lend holds the inverse permutation, the places whose particle changes and, for a large store, the gather
  // buffer of the widest component.
  const bool large = size_ > parallel_grain;
  size_t widest = 0;
  if (large)
    for (const size_t k : moving_)
      widest = std::max(widest, size_t(channels_[k].elements()) * channels_[k].element_bytes());
  const size_t index_bytes = ScratchArena::aligned(new_to_old.size() * sizeof(int32_t));
  auto* lent = static_cast<std::byte*>(scratch().lend(2 * index_bytes + widest));
  int32_t* inverse = reinterpret_cast<int32_t*>(lent);
  int32_t* changed = reinterpret_cast<int32_t*>(lent + index_bytes);
  size_t changes = 0;
  for (size_t i = 0; i < new_to_old.size(); ++i) {
    inverse[size_t(new_to_old[i])] = int32_t(i);
    changed[changes] = int32_t(i);
    changes += new_to_old[i] != int32_t(i) ? 1 : 0;
  }
  const std::span<const int32_t> old_to_new(inverse, new_to_old.size());
  // The flat channels move only the changed places when they are at most half (after a sort that merged a few
  // particles that changed cell into the rest, about a sixth on the 2D dam break); past that a full gather streams.
  const std::span<const int32_t> moved =
      2 * changes <= new_to_old.size() ? std::span<const int32_t>(changed, changes) : std::span<const int32_t>();
  if (large) {
    permute_scratch_.lent = lent + 2 * index_bytes;
    permute_scratch_.lent_bytes = widest;
    for (const size_t k : moving_) channels_[k].permute(new_to_old, old_to_new, permute_scratch_, moved);
    permute_scratch_.lent = nullptr;
    return;
  }
  // A small store: each component is too short to split, so the channels go side by side, a scratch per thread
  // (a few small-store copies of one component).
  thread_scratch_.resize(size_t(tbb::this_task_arena::max_concurrency()));
  tbb::parallel_for(tbb::blocked_range<size_t>(0, moving_.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
    Channel::PermuteScratch& scratch = thread_scratch_[size_t(tbb::this_task_arena::current_thread_index())];
    for (size_t q = r.begin(); q < r.end(); ++q) channels_[moving_[q]].permute(new_to_old, old_to_new, scratch, moved);
  });
}

}  // namespace usph::core
