// Pair loops over the host's CSR neighbor lists, and the pair-weight convention (abi.h, "Pair passes").
//
//  - usph::sdk::pair_weight(w_i, w_j): the weight of a pair term, min(w_i, w_j).
//  - Geometry<Dims, Periodic> and with_geometry(ctx, f): the scene's dimension and periodicity as compile-time
//    constants, so a 2D loop carries no z lane and a non-periodic one no minimum-image wrap.
//  - for_each_neighbor(ctx, i, f): f(j, x_ij, r) for every neighbor j of particle i.
//  - for_each_neighbor_block(g, ctx, i, positions, block, gather, compute): the gather-then-SIMD form. Neighbor
//    offsets go into a NeighborBlock of `Block` entries, `gather(q, j)` copies the caller's own j-side data into
//    its arrays, then `compute(block, count)` runs a loop without indirect loads that the compiler vectorizes
//    (`#pragma omp simd`, compiled with -fopenmp-simd).
//
// Thread-safety: pure functions of their arguments; call them from a pair kernel on the particles of its range.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "usph/abi.h"

// Forces inlining of a lambda (`[&](int q) USPH_ALWAYS_INLINE { ... }`). Inside a function compiled for several
// targets (GCC target_clones), only what is inlined is compiled for the clone's target: an out-of-line lambda runs
// the baseline code, with narrower vectors and another order of vectorized sums.
#if defined(__GNUC__)
#define USPH_ALWAYS_INLINE __attribute__((always_inline))
#else
#define USPH_ALWAYS_INLINE
#endif

namespace usph::sdk {

// The weight of a pair term of one behavior between particles i and j (abi.h, "Pair passes"): symmetric, so a
// pair force gathered on both sides conserves momentum; w in a region of uniform weight w, so blending stays
// linear; 0 when either particle carries none of the behavior, leaving w_i - w_ij >= 0 of particle i to other
// behaviors (a boundary or a solid neighbor). min() is continuous as weights fade and vectorizes (one vminpd).
constexpr double pair_weight(double wi, double wj) { return wi < wj ? wi : wj; }

// The scene's dimension and periodicity as types. diff() is x_a - x_b along `axis`, wrapped to the minimum image
// when the axis is periodic.
template <int Dims, bool Periodic>
struct Geometry {
  static_assert(Dims == 2 || Dims == 3, "usph scenes are 2D or 3D");
  static constexpr int dims = Dims;
  static constexpr bool periodic = Periodic;
  double period[3] = {0.0, 0.0, 0.0};

  Geometry() = default;
  explicit Geometry(const usph_pass_context& c) {
    for (int a = 0; a < 3; ++a) period[a] = c.period[a];
  }
  [[gnu::always_inline]] double diff(int axis, double a, double b) const {
    double d = a - b;
    if constexpr (Periodic) {
      const double L = period[axis];
      if (L > 0.0) d -= L * std::nearbyint(d / L);
    }
    return d;
  }
};

inline bool any_periodic(const usph_pass_context& c) { return c.period[0] > 0 || c.period[1] > 0 || c.period[2] > 0; }

// Calls f(Geometry<D, P>{ctx}) for the scene's D and P: four instantiations of f, chosen once per call. Mark f
// USPH_ALWAYS_INLINE inside a target_clones function.
template <class F>
[[gnu::always_inline]] inline decltype(auto) with_geometry(const usph_pass_context& c, F&& f) {
  const bool periodic = any_periodic(c);
  if (c.dimensions == 2) return periodic ? f(Geometry<2, true>(c)) : f(Geometry<2, false>(c));
  return periodic ? f(Geometry<3, true>(c)) : f(Geometry<3, false>(c));
}

// A neighbor's offset x_i - x_j with Dims components.
template <int Dims>
using Offset = std::array<double, size_t(Dims)>;

// f(int32_t j, const Offset<G::dims>& x_ij, double r) for every neighbor j of i, in list order. r < H as the grid
// measured it (recompute-and-test if a term needs r < H exactly); r is 0 for coincident particles.
template <class G, class F>
[[gnu::always_inline]] inline void for_each_neighbor(const G& g, const usph_pass_context& c, int32_t i, F&& f) {
  const double* x[3] = {c.position[0], c.position[1], c.position[2]};
  for (int32_t n = c.neighbor_offsets[i]; n < c.neighbor_offsets[i + 1]; ++n) {
    const int32_t j = c.neighbors[n];
    Offset<G::dims> d;
    double r2 = 0.0;
    for (int a = 0; a < G::dims; ++a) {
      d[size_t(a)] = g.diff(a, x[a][i], x[a][j]);
      r2 += d[size_t(a)] * d[size_t(a)];
    }
    f(j, d, std::sqrt(r2));
  }
}

// The same with the geometry chosen at run time (f must accept Offset<2> and Offset<3>: a generic lambda).
template <class F>
[[gnu::always_inline]] inline void for_each_neighbor(const usph_pass_context& c, int32_t i, F&& f) {
  with_geometry(c, [&](const auto& g) USPH_ALWAYS_INLINE { for_each_neighbor(g, c, i, f); });
}

// ---- the blocked gather-then-SIMD form ------------------------------------------------------------------------

struct Point {
  double x, y, z;
};

// Positions read from the host's arrays (three loads from three arrays per neighbor).
struct ContextPositions {
  const usph_real* x;
  const usph_real* y;
  const usph_real* z;
  explicit ContextPositions(const usph_pass_context& c) : x(c.position[0]), y(c.position[1]), z(c.position[2]) {}
  [[gnu::always_inline]] Point operator()(int32_t j) const { return Point{x[j], y[j], z[j]}; }
};

// Positions from a behavior's own packed array of structs with members x, y, z (one cache line per neighbor,
// the other members gathered with them).
template <class T>
struct PackedPositions {
  const T* p;
  [[gnu::always_inline]] Point operator()(int32_t j) const { return Point{p[j].x, p[j].y, p[j].z}; }
};

// One block of neighbors of particle i: squared distances and, when Offsets, the offsets x_i - x_j (dz = 0 in
// 2D). A pass that needs only distances (a density sum) takes NeighborBlock<Block, false> and stores nothing else.
template <int Block = 64, bool Offsets = true>
struct NeighborBlock {
  static constexpr int size = Block;
  static constexpr bool offsets = true;
  alignas(64) double dx[Block];
  alignas(64) double dy[Block];
  alignas(64) double dz[Block];
  alignas(64) double r2[Block];
};
template <int Block>
struct NeighborBlock<Block, false> {
  static constexpr int size = Block;
  static constexpr bool offsets = false;
  alignas(64) double r2[Block];
};

// For the neighbors of i in blocks of `Block`: fills b, calls gather(q, j) for each entry q so the caller copies
// its own j-side data into its arrays, then compute(b, count). In 2D, dz is 0 and r2 has no z term; keep the z
// lane out of compute with `if constexpr (G::dims == 3)`.
template <class G, class Positions, int Block, bool Offsets, class Gather, class Compute>
[[gnu::always_inline]] inline void for_each_neighbor_block(const G& g, const usph_pass_context& c, int32_t i,
                                                            const Positions& pos, NeighborBlock<Block, Offsets>& b,
                                                            Gather&& gather, Compute&& compute) {
  const Point pi = pos(i);
  const int32_t last = c.neighbor_offsets[i + 1];
  for (int32_t n0 = c.neighbor_offsets[i]; n0 < last; n0 += Block) {
    const int count = last - n0 < Block ? int(last - n0) : Block;
    for (int q = 0; q < count; ++q) {
      const int32_t j = c.neighbors[n0 + q];
      const Point pj = pos(j);
      const double dx = g.diff(0, pi.x, pj.x), dy = g.diff(1, pi.y, pj.y);
      double r2 = dx * dx + dy * dy;
      double dz = 0.0;
      if constexpr (G::dims == 3) {
        dz = g.diff(2, pi.z, pj.z);
        r2 += dz * dz;
      }
      if constexpr (Offsets) {
        b.dx[q] = dx;
        b.dy[q] = dy;
        b.dz[q] = dz;
      }
      b.r2[q] = r2;
      gather(q, j);
    }
    compute(b, count);
  }
}

}  // namespace usph::sdk
