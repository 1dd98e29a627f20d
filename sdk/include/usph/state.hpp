// usph::sdk::StateWriter / StateReader: a behavior instance's state as bytes (ABI 1.3 save_state / load_state),
// and the adapters that give a descriptor those two functions for an instance type with save() and load().
//
// The bytes are the plugin's own: native byte order and sizes, read back only by the same plugin build (the host
// refuses a checkpoint of another build before it calls load_state). The reader checks every length before it
// reads, so a truncated or damaged state is an exception (USPH_INVALID_ARGUMENT at the boundary), never a read
// past the end.
//
//   struct Instance {
//     std::vector<Body> bodies;  // Body trivially copyable
//     void save(usph::sdk::StateWriter& w) const { w.put_vector(bodies); }
//     void load(usph::sdk::StateReader& r) { bodies = r.get_vector<Body>(); }
//   };
//   d.save_state = &usph::sdk::save_state<Instance>;
//   d.load_state = &usph::sdk::load_state<Instance>;
//
// Thread-safety: a writer or reader is used by one thread.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "usph/abi.h"

namespace usph::sdk {

class StateWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>, "put() copies bytes: use a trivially copyable type");
    const auto* p = reinterpret_cast<const char*>(&value);
    bytes_.append(p, sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>, "put_vector() copies bytes: use a trivially copyable type");
    put(uint64_t(v.size()));
    if (!v.empty()) bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put_bytes(const void* data, uint64_t size) {
    put(size);
    if (size > 0) bytes_.append(static_cast<const char*>(data), size_t(size));
  }
  void put_string(const std::string& s) { put_bytes(s.data(), s.size()); }
  const std::string& bytes() const { return bytes_; }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

// Reads what a StateWriter wrote; every get checks the remaining length first and throws std::runtime_error
// ("state ends at byte 12 of 12: 8 more bytes needed for ...") when it is short.
class StateReader {
 public:
  StateReader(const void* data, uint64_t size) : data_(static_cast<const unsigned char*>(data)), size_(size) {}

  template <class T>
  T get(const char* what = "a value") {
    static_assert(std::is_trivially_copyable_v<T>, "get() copies bytes: use a trivially copyable type");
    need(sizeof(T), what);
    T value;
    std::memcpy(&value, data_ + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  template <class T>
  std::vector<T> get_vector(const char* what = "a vector") {
    const uint64_t n = get<uint64_t>(what);
    // Checked before the multiplication can overflow, and before anything is allocated.
    if (n > remaining() / (sizeof(T) ? sizeof(T) : 1)) short_of(n * sizeof(T), what);
    std::vector<T> v(static_cast<size_t>(n));
    if (n > 0) std::memcpy(v.data(), data_ + at_, size_t(n) * sizeof(T));
    at_ += n * sizeof(T);
    return v;
  }
  std::string get_string(const char* what = "a string") {
    const uint64_t n = get<uint64_t>(what);
    need(n, what);
    std::string s(reinterpret_cast<const char*>(data_ + at_), size_t(n));
    at_ += n;
    return s;
  }
  // A view of the next n bytes (a length-prefixed block put by put_bytes); valid while the source is.
  std::pair<const unsigned char*, uint64_t> get_block(const char* what = "a block") {
    const uint64_t n = get<uint64_t>(what);
    need(n, what);
    const unsigned char* p = data_ + at_;
    at_ += n;
    return {p, n};
  }
  uint64_t remaining() const { return size_ - at_; }
  uint64_t position() const { return at_; }
  // Throws unless every byte was read: trailing bytes mean the writer and reader disagree.
  void expect_end(const char* what = "the state") const {
    if (at_ != size_)
      throw std::runtime_error(std::string(what) + " has " + std::to_string(size_ - at_) +
                               " bytes left over after byte " + std::to_string(at_) + " of " + std::to_string(size_));
  }

 private:
  void need(uint64_t n, const char* what) const {
    if (n > remaining()) short_of(n, what);
  }
  [[noreturn]] void short_of(uint64_t n, const char* what) const {
    throw std::runtime_error("state ends at byte " + std::to_string(size_) + ": " + std::to_string(n) +
                             " bytes needed at byte " + std::to_string(at_) + " for " + what);
  }
  const unsigned char* data_;
  uint64_t size_;
  uint64_t at_ = 0;
};

// ABI save_state for an instance type T with `void save(StateWriter&) const` (called twice by the host: the
// size query, then the copy; the state is serialised each time, which is cheap next to a checkpoint's channels).
template <class T>
usph_status save_state(void* instance, void* buf, uint64_t capacity, uint64_t* size) noexcept {
  try {
    StateWriter w;
    static_cast<const T*>(instance)->save(w);
    *size = w.bytes().size();
    if (!buf) return USPH_OK;
    if (capacity < w.bytes().size()) return USPH_INVALID_ARGUMENT;
    std::memcpy(buf, w.bytes().data(), w.bytes().size());
    return USPH_OK;
  } catch (const std::bad_alloc&) {
    return USPH_OUT_OF_MEMORY;
  } catch (...) {
    return USPH_EXCEPTION;
  }
}

// ABI load_state for T with `void load(StateReader&)`; bytes it cannot use (too short, left over) are refused.
template <class T>
usph_status load_state(void* instance, const void* buf, uint64_t size) noexcept {
  try {
    StateReader r(buf, size);
    T loaded;
    loaded.load(r);
    r.expect_end();
    *static_cast<T*>(instance) = std::move(loaded);
    return USPH_OK;
  } catch (const std::bad_alloc&) {
    return USPH_OUT_OF_MEMORY;
  } catch (...) {
    return USPH_INVALID_ARGUMENT;
  }
}

}  // namespace usph::sdk
