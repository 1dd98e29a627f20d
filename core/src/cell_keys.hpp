// Internal to the core: the Morton cell keys of NeighborGrid's sort (cell_keys.cpp): the bit spreads and their
// inverses, and the key loop for grids without a periodic axis in the widest form the CPU has.
#pragma once

#include <cstdint>

namespace usph::core::detail {

// Interleave (spread) and de-interleave (compact) the bits of one cell coordinate: 2D keys take 32 bits a coordinate,
// 3D keys 21.
inline uint64_t spread2(uint64_t v) {
  v &= 0xffffffffull;
  v = (v | (v << 16)) & 0x0000ffff0000ffffull;
  v = (v | (v << 8)) & 0x00ff00ff00ff00ffull;
  v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0full;
  v = (v | (v << 2)) & 0x3333333333333333ull;
  v = (v | (v << 1)) & 0x5555555555555555ull;
  return v;
}
inline uint64_t compact2(uint64_t v) {
  v &= 0x5555555555555555ull;
  v = (v | (v >> 1)) & 0x3333333333333333ull;
  v = (v | (v >> 2)) & 0x0f0f0f0f0f0f0f0full;
  v = (v | (v >> 4)) & 0x00ff00ff00ff00ffull;
  v = (v | (v >> 8)) & 0x0000ffff0000ffffull;
  v = (v | (v >> 16)) & 0x00000000ffffffffull;
  return v;
}
inline uint64_t spread3(uint64_t v) {
  v &= 0x1fffffull;
  v = (v | (v << 32)) & 0x1f00000000ffffull;
  v = (v | (v << 16)) & 0x1f0000ff0000ffull;
  v = (v | (v << 8)) & 0x100f00f00f00f00full;
  v = (v | (v << 4)) & 0x10c30c30c30c30c3ull;
  v = (v | (v << 2)) & 0x1249249249249249ull;
  return v;
}
inline uint64_t compact3(uint64_t v) {
  v &= 0x1249249249249249ull;
  v = (v | (v >> 2)) & 0x10c30c30c30c30c3ull;
  v = (v | (v >> 4)) & 0x100f00f00f00f00full;
  v = (v | (v >> 8)) & 0x1f0000ff0000ffull;
  v = (v | (v >> 16)) & 0x1f00000000ffffull;
  v = (v | (v >> 32)) & 0x1fffffull;
  return v;
}

// keys[i] for particles [begin, end) of a grid without a periodic axis: the Morton key of the cell
// floor((x - origin) / cell), each coordinate clamped to [0, top]. Every form gives the same keys. Thread-safe (no
// state); the form is picked once at load time, capped by USPH_SIMD as the list forms are.
using OpenKeysFn = void (*)(const double* const x[3], int dims, const double* origin, const double* cell,
                            const int64_t* top, int32_t begin, int32_t end, uint64_t* keys);
extern const OpenKeysFn open_keys;

}  // namespace usph::core::detail
