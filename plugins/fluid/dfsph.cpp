// fluid: divergence-free SPH after Bender & Koschier 2015 (SCA) and 2017 (TVCG, "Divergence-free SPH for
// incompressible and viscous fluids"): a divergence-free solve on the velocities at the start of the step (their
// Algorithm 2) and a constant-density solve on the predicted velocities after every other force (Algorithm 3), both
// warm-started from the previous step's kappa, in the volume form SPlisHSPlasH uses for several fluids (densities
// as ratios rho/rho0, V_j = m_j / rho0_j, pressure acceleration -sum_j V_j (kappa_i + rho0_j/rho0_i kappa_j) grad W
// and -V_b kappa_i grad W against boundary particles). The iteration is SPlisHSPlasH's Jacobi form of eq. 12:
// kappa_i -= min(s_i - (A kappa)_i, 0) alpha_i / dt^k. Pair terms carry the pair weight min(w_i, w_j), boundary
// terms w_i, as in WCSPH.
//
// How it sits in the host's stages: alpha (and the density) in the density stage (a pass, which also stores
// V_j grad W_ij per list entry for the solves' loops, fluid.hpp); the divergence solve from the state hook
// (before the equation-of-state pass packs the velocities for the viscous forces), with the previous step's dt;
// the constant-density solve from the integrate hook, after the host's v += dt a, x += dt v with the non-pressure
// accelerations: it corrects v by dt a_p and x by dt^2 a_p. The stored gradients are those of the positions
// in the begin stage, so every sum sees the neighborhood of the lists.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "fluid.hpp"

namespace usph_fluid {

void Dfsph::resize(size_t n) {
  factor.resize(n);
  source.resize(n);
  kappa.resize(n);
  accel.resize(3 * n);
  rest.resize(n);
  partner.resize(n);
  role.resize(n);
  error.resize(n);
  deficient.resize(n);
  force_compression.resize(n);
  density_impulse.resize(3 * n);
}

namespace {

constexpr uint32_t pass_divergence_source = usph::sdk::pass_index(passes, "dfsph_divergence_source");
constexpr uint32_t pass_accel = usph::sdk::pass_index(passes, "dfsph_accel");
constexpr uint32_t pass_divergence_update = usph::sdk::pass_index(passes, "dfsph_divergence_update");
constexpr uint32_t pass_apply_divergence = usph::sdk::pass_index(passes, "dfsph_apply_divergence");
constexpr uint32_t pass_density_source = usph::sdk::pass_index(passes, "dfsph_density_source");
constexpr uint32_t pass_density_update = usph::sdk::pass_index(passes, "dfsph_density_update");
constexpr uint32_t pass_apply_density = usph::sdk::pass_index(passes, "dfsph_apply_density");
constexpr uint32_t pass_reaction = usph::sdk::pass_index(passes, "dfsph_reaction");

bool active(const usph_pass_context& c, int32_t i) { return usph::sdk::weight(c, i) > 0.0 && !is_boundary(c, i); }

// i's list entries in the factor pass's store: j and the gradient components (unit stride), count of them.
// Entries that take no part hold 0, and particles that take no part have kappa = 0 and accel = 0, so the loops over
// a row need no test and vectorize (gathers of j's values).
struct Row {
  const int32_t* j;
  const float* gx;
  const float* gy;
  const float* gz;  // null in 2D
  int32_t count;
};

template <int D>
[[gnu::always_inline]] inline Row row(const Dfsph& s, const usph_pass_context& c, int32_t i) {
  const int32_t first = c.neighbor_offsets[i];
  return Row{c.neighbors + first, s.gradient(0) + first, s.gradient(1) + first,
             D == 3 ? s.gradient(2) + first : nullptr, c.neighbor_offsets[i + 1] - first};
}

// Runs body(g, i, w_i) for the active particles of the range with the scene's geometry as a type.
template <class Body>
[[gnu::always_inline]] inline void each_active(const usph_pass_context& c, Body&& body) {
  usph::sdk::with_geometry(c, [&](const auto& g) USPH_ALWAYS_INLINE {
    for (int32_t i = c.begin; i < c.end; ++i)
      if (active(c, i)) body(g, i, usph::sdk::weight(c, i));
  });
}

double& stored_kappa(const usph_pass_context& c, Dfsph::Mode mode, int32_t i) {
  return usph::sdk::data(c, kappa, mode == Dfsph::density ? 0u : 1u)[i];
}

}  // namespace

// ---- density stage: alpha_i = 1 / (|sum_j V_j grad W_ij|^2 + sum_fluid |V_j grad W_ij|^2) (eq. 11) -------------

namespace {

// Evaluates V_j grad W_ij for i's list entries in blocks (0 for an entry that takes no part: role 0, beyond the
// support, coincident), stores them for the solves and sums the factor's terms. It also sums the density, as the
// WCSPH density pass would (every neighbor's volume, wcsph.cpp), which under DFSPH leaves that pass: one gather of
// the neighbors' positions instead of two.
template <class G, uint32_t Type>
[[gnu::always_inline]] inline void factor_impl(const usph_pass_context& c, const G& geometry) {
  constexpr int D = G::dims;
  Instance& in = instance(c);
  Dfsph& s = in.solver;
  const auto k = usph::sdk::kernel_of(c);
  // Below this the particle is alone: no pressure (SPlisHSPlasH's m_eps, made relative to the spacing).
  const double eps = 1e-6 / (c.spacing * c.spacing);
  const double h2 = k.support_sq, quarter_h2 = 0.25 * h2, w0 = k.value(0.0);
  const double* volumes = usph::sdk::data(c, volume);
  const usph::sdk::ContextPositions positions{c};
  const double* role = s.role.data();
  float* store[3] = {s.pair_gradient.data(), s.pair_gradient.data() + s.entries,
                     D == 3 ? s.pair_gradient.data() + 2 * s.entries : nullptr};
  usph::sdk::NeighborBlock<kBlock> nb;
  alignas(64) double part[kBlock];
  alignas(64) double volume[kBlock];
  for (int32_t i = c.begin; i < c.end; ++i) {
    s.factor[size_t(i)] = 0.0;
    if (!active(c, i)) continue;
    double gx = 0, gy = 0, gz = 0, sum = 0, number = volumes[i] * w0;
    int32_t n = c.neighbor_offsets[i];
    auto gather = [&](int q, int32_t j) USPH_ALWAYS_INLINE { part[q] = role[j], volume[q] = volumes[j]; };
    auto compute = [&](const usph::sdk::NeighborBlock<kBlock>& b, int count) USPH_ALWAYS_INLINE {
      double sx = gx, sy = gy, sz = gz, ss = sum, sn = number;
      float* out0 = store[0] + n;
      float* out1 = store[1] + n;
      float* out2 = D == 3 ? store[2] + n : nullptr;
#pragma omp simd reduction(+ : sx, sy, sz, ss, sn)
      for (int q = 0; q < count; ++q) {
        const bool in_support = b.r2[q] < h2;
        const bool inside = in_support && b.r2[q] > 0.0 && part[q] != 0.0;
        const double r = std::sqrt(in_support ? b.r2[q] : quarter_h2);
        sn += in_support ? volume[q] * k.template value_in_support<Type>(r * k.inv_support) : 0.0;
        const double dw = k.template derivative_over_r_in_support<Type>(r * k.inv_support, 1.0 / r);
        const double v = inside ? std::abs(part[q]) * dw : 0.0;
        const double x = v * b.dx[q], y = v * b.dy[q], z = D == 3 ? v * b.dz[q] : 0.0;
        out0[q] = float(x);
        out1[q] = float(y);
        if constexpr (D == 3) out2[q] = float(z);
        sx += x, sy += y, sz += z;
        ss += part[q] > 0.0 ? x * x + y * y + z * z : 0.0;
      }
      gx = sx, gy = sy, gz = sz, sum = ss, number = sn;
      n += count;
    };
    usph::sdk::for_each_neighbor_block(geometry, c, i, positions, nb, gather, compute);
    c.density[i] = usph::sdk::get(c, rest_density, i) * number;
    sum += gx * gx + gy * gy + gz * gz;
    s.factor[size_t(i)] = sum > eps ? 1.0 / sum : 0.0;
  }
}

template <uint32_t Type>
[[gnu::always_inline]] inline void factor_for_kernel(const usph_pass_context& c) {
  usph::sdk::with_geometry(
      c, [&](const auto& g) USPH_ALWAYS_INLINE { factor_impl<std::decay_t<decltype(g)>, Type>(c, g); });
}

}  // namespace

USPH_FLUID_CLONES void dfsph_factor(const usph_pass_context& c) {
  if (!instance(c).dfsph) return;
  c.kernel == USPH_KERNEL_WENDLAND_C2 ? factor_for_kernel<USPH_KERNEL_WENDLAND_C2>(c)
                                      : factor_for_kernel<USPH_KERNEL_CUBIC_SPLINE>(c);
}

// ---- the two solves' passes ------------------------------------------------------------------------------------

namespace {

// sum_j V_j (f_i - f_j) . grad W_ij for a per-particle vector field f (boundary values are the walls').
template <class G>
[[gnu::always_inline]] inline double compression_rate(const usph_pass_context& c, double* const* f, int32_t i) {
  constexpr int D = G::dims;
  const Row r = row<D>(instance(c).solver, c, i);
  const double* f0 = f[0];
  const double* f1 = f[1];
  const double* f2 = D == 3 ? f[2] : f1;
  const double fx = f0[i], fy = f1[i], fz = D == 3 ? f2[i] : 0.0;
  double rate = 0.0;
#pragma omp simd reduction(+ : rate)
  for (int32_t q = 0; q < r.count; ++q) {
    const int32_t j = r.j[q];
    double t = (fx - f0[j]) * r.gx[q] + (fy - f1[j]) * r.gy[q];
    if constexpr (D == 3) t += (fz - f2[j]) * r.gz[q];
    rate += t;
  }
  return rate;
}

// The density change rate over rho0: the compression rate of the velocities.
template <class G>
[[gnu::always_inline]] inline double density_rate(const usph_pass_context& c, int32_t i) {
  return compression_rate<G>(c, c.velocity, i);
}

// Resets the solve's arrays of the range; what the pair loops gather from j (rest, partner) is set here too.
void clear_range(const usph_pass_context& c) {
  Dfsph& s = instance(c).solver;
  for (int32_t i = c.begin; i < c.end; ++i) {
    const size_t u = size_t(i);
    s.source[u] = s.kappa[u] = s.error[u] = 0.0;
    s.accel[3 * u] = s.accel[3 * u + 1] = s.accel[3 * u + 2] = 0.0;
    s.deficient[u] = 0;
    s.force_compression[u] = 0.0;
    const bool takes_part = active(c, i);
    s.rest[u] = takes_part ? usph::sdk::get(c, rest_density, i) : 0.0;
    // A static boundary or a solid faces i with i's whole weight w_i.
    const bool wall = is_boundary(c, i) || usph::sdk::weight(c, i) == 0.0;
    s.partner[u] = wall ? std::numeric_limits<double>::infinity() : usph::sdk::weight(c, i);
    s.density_impulse[3 * u] = s.density_impulse[3 * u + 1] = s.density_impulse[3 * u + 2] = 0.0;
  }
}

// (A kappa)_i / dt = sum_j V_j (a_i - a_j) . grad W_ij + sum_b V_b a_i . grad W_ib (a_b = 0).
template <class G>
[[gnu::always_inline]] inline double accel_divergence(const usph_pass_context& c, int32_t i) {
  constexpr int D = G::dims;
  const Dfsph& s = instance(c).solver;
  const Row r = row<D>(s, c, i);
  const double* a = s.accel.data();
  const double ax = a[3 * size_t(i)], ay = a[3 * size_t(i) + 1], az = a[3 * size_t(i) + 2];
  double sum = 0.0;
#pragma omp simd reduction(+ : sum)
  for (int32_t q = 0; q < r.count; ++q) {
    const size_t j = size_t(r.j[q]);
    double t = (ax - a[3 * j]) * r.gx[q] + (ay - a[3 * j + 1]) * r.gy[q];
    if constexpr (D == 3) t += (az - a[3 * j + 2]) * r.gz[q];
    sum += t;
  }
  return sum;
}

// a_i = -sum_j w_ij V_j (kappa_i + rho0_j / rho0_i kappa_j) grad W_ij - sum_b w_i V_b kappa_i grad W_ib (kappa_b
// = 0). Weighted: with the pair weights (the pressure applied), else w = 1 (inside a solve). Uniform: one rest
// density, so rho0_j / rho0_i = 1 on every particle that takes part.
template <bool Weighted, bool Uniform>
[[gnu::always_inline]] inline void accel_impl(const usph_pass_context& c) {
  Dfsph& s = instance(c).solver;
  const double* kappa_j = s.kappa.data();
  const double* rest_j = s.rest.data();
  const double* partner = s.partner.data();
  each_active(c, [&](const auto& g, int32_t i, double wi) USPH_ALWAYS_INLINE {
    constexpr int D = std::decay_t<decltype(g)>::dims;
    const Row r = row<D>(s, c, i);
    const double ki = s.kappa[size_t(i)], inv_rho0 = 1.0 / s.rest[size_t(i)];
    double ax = 0, ay = 0, az = 0;
#pragma omp simd reduction(+ : ax, ay, az)
    for (int32_t q = 0; q < r.count; ++q) {
      const int32_t j = r.j[q];
      double sum = Uniform ? ki + kappa_j[j] : ki + rest_j[j] * inv_rho0 * kappa_j[j];
      if constexpr (Weighted) sum *= usph::sdk::pair_weight(wi, partner[j]);
      ax -= sum * r.gx[q];
      ay -= sum * r.gy[q];
      if constexpr (D == 3) az -= sum * r.gz[q];
    }
    double* out = s.accel.data() + 3 * size_t(i);
    out[0] = ax, out[1] = ay, out[2] = az;
  });
}

}  // namespace

USPH_FLUID_CLONES void dfsph_divergence_source(const usph_pass_context& c) {
  Dfsph& s = instance(c).solver;
  const int32_t few = c.dimensions == 3 ? 20 : 7;
  clear_range(c);
  each_active(c, [&](const auto& g, int32_t i, double) USPH_ALWAYS_INLINE {
    const size_t u = size_t(i);
    // With a free surface only compression is corrected, and a particle short of neighbors (at the surface) is
    // left alone; a fluid that fills its domain corrects both signs.
    const double rate = density_rate<std::decay_t<decltype(g)>>(c, i);
    if (s.two_sided) {
      s.source[u] = rate;
      s.kappa[u] = 0.5 * std::clamp(stored_kappa(c, Dfsph::divergence, i), -0.5, 0.5) / s.dt;
      return;
    }
    s.source[u] = std::max(rate, 0.0);
    s.deficient[u] = c.neighbor_offsets[i + 1] - c.neighbor_offsets[i] < few;
    if (s.deficient[u]) s.source[u] = 0.0;
    // Warm start: half the last step's value (stored times dt), capped as SPlisHSPlasH does.
    s.kappa[u] = s.source[u] > 0.0 ? 0.5 * std::min(stored_kappa(c, Dfsph::divergence, i), 0.5) / s.dt : 0.0;
  });
}

USPH_FLUID_CLONES void dfsph_density_source(const usph_pass_context& c) {
  Dfsph& s = instance(c).solver;
  clear_range(c);
  each_active(c, [&](const auto& g, int32_t i, double) USPH_ALWAYS_INLINE {
    const size_t u = size_t(i);
    using G = std::decay_t<decltype(g)>;
    s.source[u] = c.density[i] / s.rest[u] + s.dt * density_rate<G>(c, i);
    // Compression only; a non-finite acceleration is left to the host's check of the step.
    const double pushed = compression_rate<G>(c, c.acceleration, i);
    s.force_compression[u] = pushed > 0.0 && std::isfinite(pushed) ? pushed : 0.0;
    // Warm start: half the last step's value (stored times dt^2), capped as SPlisHSPlasH does.
    const double stored = stored_kappa(c, Dfsph::density, i);
    if (s.two_sided)
      s.kappa[u] = 0.5 * std::clamp(stored, -0.00025, 0.00025) / (s.dt * s.dt);
    else
      s.kappa[u] = s.source[u] > 1.0 ? 0.5 * std::min(stored, 0.00025) / (s.dt * s.dt) : 0.0;
  });
}

USPH_FLUID_CLONES void dfsph_accel(const usph_pass_context& c) {
  const bool weighted = instance(c).solver.weighted, uniform = usph::sdk::uniform(c, rest_density);
  if (weighted)
    uniform ? accel_impl<true, true>(c) : accel_impl<true, false>(c);
  else
    uniform ? accel_impl<false, true>(c) : accel_impl<false, false>(c);
}

namespace {
// Jacobi's relaxation. The one-sided iteration only raises kappa and converges at 1; the two-sided one diverged at 1
// on the Taylor-Green vortex (mean error 1.8e3 after 100 iterations in its first step), so it takes half steps.
double relaxation(const Dfsph& s) { return s.two_sided ? 0.5 : 1.0; }
}  // namespace

USPH_FLUID_CLONES void dfsph_divergence_update(const usph_pass_context& c) {
  Dfsph& s = instance(c).solver;
  each_active(c, [&](const auto& g, int32_t i, double) USPH_ALWAYS_INLINE {
    const size_t u = size_t(i);
    double residual = s.target - s.source[u] - s.dt * accel_divergence<std::decay_t<decltype(g)>>(c, i);
    if (!s.two_sided) residual = s.deficient[u] ? 0.0 : std::min(residual, 0.0);
    s.kappa[u] -= relaxation(s) * residual * s.factor[u] / s.dt;
    s.error[u] = std::abs(residual);
  });
}

USPH_FLUID_CLONES void dfsph_density_update(const usph_pass_context& c) {
  Dfsph& s = instance(c).solver;
  each_active(c, [&](const auto& g, int32_t i, double) USPH_ALWAYS_INLINE {
    const size_t u = size_t(i);
    double residual = s.target - s.source[u] - s.dt * s.dt * accel_divergence<std::decay_t<decltype(g)>>(c, i);
    if (!s.two_sided) residual = std::min(residual, 0.0);
    s.kappa[u] -= relaxation(s) * residual * s.factor[u] / (s.dt * s.dt);
    s.error[u] = std::abs(residual);
  });
}

void dfsph_apply_divergence(const usph_pass_context& c) {
  Dfsph& s = instance(c).solver;
  for (int32_t i = c.begin; i < c.end; ++i) {
    if (!active(c, i)) continue;
    for (uint32_t a = 0; a < c.dimensions; ++a) c.velocity[a][i] += s.dt * s.accel[3 * size_t(i) + a];
    stored_kappa(c, Dfsph::divergence, i) = s.kappa[size_t(i)] * s.dt;
  }
}

// After the host's update with the predicted velocity: v += dt a_p, x += dt^2 a_p; the pressure for output.
void dfsph_apply_density(const usph_pass_context& c) {
  Dfsph& s = instance(c).solver;
  for (int32_t i = c.begin; i < c.end; ++i) {
    if (!active(c, i)) continue;
    for (uint32_t a = 0; a < c.dimensions; ++a) {
      c.velocity[a][i] += s.dt * s.accel[3 * size_t(i) + a];
      c.position[a][i] += s.dt * s.dt * s.accel[3 * size_t(i) + a];
    }
    const double ki = s.kappa[size_t(i)];
    const double rho0 = usph::sdk::get(c, rest_density, i);
    c.pressure[i] = (s.two_sided ? ki : std::max(ki, 0.0)) * c.density[i] * c.density[i] / rho0;
    stored_kappa(c, Dfsph::density, i) = ki * s.dt * s.dt;
  }
}

// ---- solids: the reaction of the solves' boundary terms ----------------------------------------------------------
//
// A solid neighbor b pushes fluid particle i by a_i = -w_i kappa_i V_b grad_i W_ib (accel_impl, kappa_b = 0), so b
// takes F_b = sum_i m_i w_i kappa_i V_b grad_i W_ib, gathered on b's side from the same float-rounded gradient the
// factor pass stored in i's row (the same operations on x_b - x_i = -(x_i - x_b), so the same bits): the impulses
// cancel to round-off. The divergence-free solve's impulse joins b's pending reaction at once (its velocity change
// to the fluid survives a retried step: the host saves velocities after the state stage); the constant-density
// solve's waits for the step to be accepted (end stage). The forces stage hands a share of the pending impulse J on
// as the force beta J / dt_prev, and the end stage keeps what the step did not deliver, J (1 - beta dt / dt_prev):
// the solids integrate the forces before the constant-density solve runs, so they feel its pressure a step late,
// spread over about 1 / beta steps (fluid README, "Solids under DFSPH": a full hand-on is unstable with the added
// mass of a light body), and total momentum, counted with J, is exact.

namespace {

// The share beta of the pending reaction a solid receives per step.
constexpr double kReactionShare = 0.2;

template <class G, uint32_t Type>
[[gnu::always_inline]] inline void reaction_impl(const usph_pass_context& c, const G& geometry) {
  constexpr int D = G::dims;
  Instance& in = instance(c);
  Dfsph& s = in.solver;
  const auto k = usph::sdk::kernel_of(c);
  const double h2 = k.support_sq, quarter_h2 = 0.25 * h2;
  // The begin stage's positions: this pass runs after the constant-density solve has moved the particles.
  usph::sdk::ContextPositions positions{c};
  const double* x0 = s.begin_position.data();
  const size_t n = size_t(c.particle_count);
  positions.x = x0, positions.y = x0 + n, positions.z = x0 + 2 * n;
  const double* kappa = s.kappa.data();
  usph::sdk::NeighborBlock<kBlock> nb;
  alignas(64) double push[kBlock];  // m_j w_j kappa_j: 0 unless j is a fluid particle under pressure
  double* pending[3] = {usph::sdk::data(c, reaction, 0), usph::sdk::data(c, reaction, 1),
                        usph::sdk::data(c, reaction, 2)};
  for (int32_t b = c.begin; b < c.end; ++b) {
    const double vb = -s.role[size_t(b)];
    if (!is_solid(c, b) || !(vb > 0.0)) continue;
    double fx = 0, fy = 0, fz = 0;
    auto gather = [&](int q, int32_t j) USPH_ALWAYS_INLINE {
      // kappa_j = 0 off the fluid, where mass may be undefined (a static boundary's).
      push[q] = kappa[j] != 0.0 ? c.mass[j] * usph::sdk::weight(c, j) * kappa[j] : 0.0;
    };
    auto compute = [&](const usph::sdk::NeighborBlock<kBlock>& blk, int count) USPH_ALWAYS_INLINE {
      double sx = fx, sy = fy, sz = fz;
#pragma omp simd reduction(+ : sx, sy, sz)
      for (int q = 0; q < count; ++q) {
        // As factor_impl evaluates it in i's row, with x_b - x_i in place of x_i - x_b.
        const bool in_support = blk.r2[q] < h2;
        const bool inside = in_support && blk.r2[q] > 0.0;
        const double r = std::sqrt(in_support ? blk.r2[q] : quarter_h2);
        const double dw = k.template derivative_over_r_in_support<Type>(r * k.inv_support, 1.0 / r);
        const double v = inside ? vb * dw : 0.0;
        // grad_i W_ib = -(the gradient at b)
        sx -= push[q] * double(float(v * blk.dx[q]));
        sy -= push[q] * double(float(v * blk.dy[q]));
        if constexpr (D == 3) sz -= push[q] * double(float(v * blk.dz[q]));
      }
      fx = sx, fy = sy, fz = sz;
    };
    usph::sdk::for_each_neighbor_block(geometry, c, b, positions, nb, gather, compute);
    const double f[3] = {fx, fy, fz};
    for (int a = 0; a < D; ++a) {
      if (s.mode == Dfsph::divergence)
        pending[a][b] += s.dt * f[a];
      else
        s.density_impulse[3 * size_t(b) + size_t(a)] = s.dt * f[a];
    }
  }
}

template <uint32_t Type>
[[gnu::always_inline]] inline void reaction_for_kernel(const usph_pass_context& c) {
  usph::sdk::with_geometry(
      c, [&](const auto& g) USPH_ALWAYS_INLINE { reaction_impl<std::decay_t<decltype(g)>, Type>(c, g); });
}

}  // namespace

void dfsph_reaction(const usph_pass_context& c) {
  c.kernel == USPH_KERNEL_WENDLAND_C2 ? reaction_for_kernel<USPH_KERNEL_WENDLAND_C2>(c)
                                      : reaction_for_kernel<USPH_KERNEL_CUBIC_SPLINE>(c);
}

// Forces stage: a share of the pending impulse as a force over the step, beta J / dt_prev (the step is not chosen
// yet).
void dfsph_deliver_reaction(const usph_pass_context& c) {
  const double dt = instance(c).solver.delivery_dt;
  if (!(dt > 0.0)) return;
  for (uint32_t a = 0; a < c.dimensions; ++a) {
    const double* pending = usph::sdk::data(c, reaction, a);
    for (int32_t i = c.begin; i < c.end; ++i)
      if (pending[i] != 0.0 && is_solid(c, i)) c.acceleration[a][i] += kReactionShare * pending[i] / (c.mass[i] * dt);
  }
}

// End stage of an accepted step: J <- J - beta (J / dt_prev) dt + the constant-density solve's impulse.
void dfsph_commit_reaction(const usph_pass_context& c) {
  const Dfsph& s = instance(c).solver;
  const double kept = s.delivery_dt > 0.0 ? 1.0 - kReactionShare * c.dt / s.delivery_dt : 1.0;
  for (uint32_t a = 0; a < c.dimensions; ++a) {
    double* pending = usph::sdk::data(c, reaction, a);
    for (int32_t i = c.begin; i < c.end; ++i)
      if (is_solid(c, i)) pending[i] = pending[i] * kept + s.density_impulse[3 * size_t(i) + a];
  }
}

// ---- the solves (serial hooks running the passes) -----------------------------------------------------------------

namespace {

usph_status run(const usph_pass_context& c, uint32_t pass) { return c.host->run_pass(c.host_context, pass); }

// Mean of the residuals over the particles that carry the fluid.
double mean_error(const usph_pass_context& c, double count) {
  double sum = 0.0;
  c.host->reduce(c.host_context, instance(c).solver.error.data(), USPH_REDUCE_SUM, &sum);
  return count > 0.0 ? sum / count : 0.0;
}

double fluid_count(const usph_pass_context& c) {
  double n = 0.0;
  for (int32_t i = 0; i < c.particle_count; ++i) n += active(c, i) ? 1.0 : 0.0;
  return n;
}

// A fluid that fills its domain keeps its volume: a uniform part of the source (the kernel's sum on the lattice,
// about 1e-3 off 1) is one no pressure can change, since a uniform kappa pushes nowhere. Its solves aim at the
// source's mean (the sources are 0 off the active particles).
double mean_of(const usph_pass_context& c, const std::vector<double>& source) {
  double sum = 0.0;
  c.host->reduce(c.host_context, source.data(), USPH_REDUCE_SUM, &sum);
  const double n = fluid_count(c);
  return n > 0.0 ? sum / n : 0.0;
}

// The pressure acceleration with the pair weights, then the pass that applies it.
usph_status apply(const usph_pass_context& c, uint32_t apply_pass) {
  Dfsph& s = instance(c).solver;
  s.weighted = true;
  const usph_status st = run(c, pass_accel);
  s.weighted = false;
  return st != USPH_OK ? st : run(c, apply_pass);
}

struct SolveResult {
  int iterations = 0;
  double error = 0.0;
  usph_status status = USPH_OK;
};

// Iterates accel + update until the mean residual is at most `tolerance` (and at least min_iterations times).
SolveResult iterate(const usph_pass_context& c, uint32_t update, double tolerance, int min_iterations) {
  SolveResult r;
  const int most = int(usph::sdk::get(c, max_iterations, 0));
  const double count = fluid_count(c);
  do {
    if ((r.status = run(c, pass_accel)) != USPH_OK || (r.status = run(c, update)) != USPH_OK) return r;
    r.error = mean_error(c, count);
    ++r.iterations;

  } while ((r.error > tolerance || r.iterations < min_iterations) && r.iterations < most);
  return r;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// Warns once per run when a solve stops at max_iterations; an error ten times the tolerance is a blow-up.
usph_status judge(const usph_pass_context& c, const SolveResult& r, double tolerance, const char* what, bool& warned) {
  if (r.status != USPH_OK) return r.status;
  const int most = int(usph::sdk::get(c, max_iterations, 0));
  if (r.error > 10.0 * tolerance) {
    const std::string msg = std::string("DFSPH ") + what + " solve: mean error " + number(r.error) + " after " +
                            std::to_string(r.iterations) + " iterations is above 10 x its tolerance " +
                            number(tolerance) + "; the step is retried at half the size";
    usph::sdk::report(c, USPH_LOG_ERROR, msg.c_str());
    return USPH_UNSTABLE;
  }
  if (r.iterations >= most && r.error > tolerance && !warned) {
    warned = true;
    const std::string msg = std::string("DFSPH ") + what + " solve did not converge in max_iterations = " +
                            std::to_string(most) + " at t = " + number(c.time) + " s: mean error " + number(r.error) +
                            " against the tolerance " + number(tolerance) +
                            " (said once per run; raise max_iterations or lower the scene's cfl)";
    usph::sdk::report(c, USPH_LOG_WARNING, msg.c_str());
  }
  return USPH_OK;
}

}  // namespace

usph_status dfsph_divergence_solve(const usph_pass_context& c) {
  Dfsph& s = instance(c).solver;
  if (!(c.dt > 0.0)) return USPH_OK;  // the first step: no previous dt, and the fluid starts at rest
  s.mode = Dfsph::divergence;
  s.dt = c.dt;
  if (const usph_status st = run(c, pass_divergence_source); st != USPH_OK) return st;
  s.target = s.two_sided ? mean_of(c, s.source) : 0.0;
  const double tolerance = usph::sdk::get(c, divergence_tolerance, 0) / s.dt;
  const SolveResult r = iterate(c, pass_divergence_update, tolerance, 1);
  ++s.divergence_solves;
  s.divergence_iterations += r.iterations;
  s.max_divergence_iterations = std::max(s.max_divergence_iterations, r.iterations);
  // The divergence error is a rate: judged as the density change over the step, like the tolerance.
  SolveResult scaled = r;
  scaled.error *= s.dt;
  if (const usph_status st = judge(c, scaled, tolerance * s.dt, "divergence-free", s.warned_divergence); st != USPH_OK)
    return st;
  if (const usph_status st = apply(c, pass_apply_divergence); st != USPH_OK) return st;
  return s.solids ? run(c, pass_reaction) : USPH_OK;
}

usph_status dfsph_density_solve(const usph_pass_context& c) {
  Dfsph& s = instance(c).solver;
  s.mode = Dfsph::density;
  s.dt = c.dt;
  if (const usph_status st = run(c, pass_density_source); st != USPH_OK) return st;
  s.max_force_compression = 0.0;
  for (double v : s.force_compression) s.max_force_compression = std::max(s.max_force_compression, v);
  s.target = s.two_sided ? mean_of(c, s.source) : 1.0;
  const double tolerance = usph::sdk::get(c, density_tolerance, 0);
  const SolveResult r = iterate(c, pass_density_update, tolerance, 2);
  ++s.density_solves;
  s.density_iterations += r.iterations;
  s.max_density_iterations = std::max(s.max_density_iterations, r.iterations);
  if (const usph_status st = judge(c, r, tolerance, "constant-density", s.warned_density); st != USPH_OK) return st;
  if (const usph_status st = apply(c, pass_apply_density); st != USPH_OK) return st;
  return s.solids ? run(c, pass_reaction) : USPH_OK;
}

}  // namespace usph_fluid
