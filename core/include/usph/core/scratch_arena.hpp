// ScratchArena: one buffer, the size of the store's largest scratch need, lent in turn to the phases of a step
// that each need scratch as long as the store and never overlap: the neighbor grid's key sort, the store's
// permutation, the integrator's copy of the state a rejected step rolls back to. One buffer instead of one per
// phase (issue 14, mark 4: each phase kept its own, 84 bytes per particle of the store in all).
//
// Preconditions: a lend invalidates every earlier one, and its contents are unspecified (nothing survives from one
// lend to the next). Thread-safety: lent by the thread that runs the step; the tasks it starts may use the region.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>

namespace usph::core {

class ScratchArena {
 public:
  ScratchArena() = default;
  // A copy starts empty: scratch carries nothing worth copying.
  ScratchArena(const ScratchArena&) {}
  ScratchArena& operator=(const ScratchArena&) { return *this; }

  // At least `bytes` bytes, 64-byte aligned. Grows to exactly what is asked (no doubling), never shrinks; fresh
  // pages are not touched until used.
  void* lend(size_t bytes) {
    if (bytes > capacity_) {
      data_.reset();
      data_.reset(static_cast<std::byte*>(::operator new(bytes, std::align_val_t(64))));
      capacity_ = bytes;
    }
    return data_.get();
  }
  size_t capacity() const { return capacity_; }

  // Rounds a piece's size up so the next piece carved after it stays 64-byte aligned.
  static size_t aligned(size_t bytes) { return (bytes + 63) & ~size_t(63); }

 private:
  struct Free {
    void operator()(std::byte* p) const { ::operator delete(p, std::align_val_t(64)); }
  };
  std::unique_ptr<std::byte[], Free> data_;
  size_t capacity_ = 0;
};

}  // namespace usph::core
