// Internal to the core: one row's neighbor list for NeighborGrid's builds (neighbor_list_row.cpp).
#pragma once

#include <cstdint>
#include <string>

namespace usph::core::detail {

// One row's list, in the widest vector form the CPU has (picked once at load time; the core is built for baseline
// x86-64): writes to out, in candidate order, cj[e] for every candidate e closer than sqrt(h2) to (xi, yi, zi)
// whose index is not `self`, and returns how many. The arrays hold `padded` entries (a multiple of 8), padding at
// 1e300 (never a hit); out has room for padded + 8. Z = false (2D) carries no z lane. Distances are computed as
// in the scalar form, so every form lists the same neighbors in the same order. Thread-safe (no state).
using ListRowFn = int32_t (*)(double xi, double yi, double zi, double h2, const double* cx, const double* cy,
                              const double* cz, const int32_t* cj, int32_t padded, int32_t self, int32_t* out);
extern const ListRowFn list_row_3d;
extern const ListRowFn list_row_2d;
// "avx512", "avx2", "sse2" or "scalar": the form picked (USPH_SIMD=avx2 or sse2 caps it).
const char* list_row_form();
// The widest vector form the environment variable USPH_SIMD allows: "avx512" (also when unset), "avx2" or "sse2",
// so the tests can run every form the CPU has. Read at load time by every form picker of the core.
std::string simd_cap();

}  // namespace usph::core::detail
