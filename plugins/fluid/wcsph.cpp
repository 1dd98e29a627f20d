// fluid: weakly compressible SPH after Becker & Teschner 2007, "Weakly compressible SPH for free surface flows"
// (eq. 7 Tait equation of state, eq. 10 artificial viscosity), in the number-density form of Solenthaler &
// Pajarola 2008 (eq. 4-8), with the laminar viscosity of Morris, Fox & Zhu 1997 (eq. 8), XSPH (Monaghan 1989) and
// the boundary pressure and friction of Akinci et al. 2012 (eq. 10), walls at their own pressure after Adami, Hu &
// Adams 2012 (eq. 27; boundary.cpp). Pair terms between fluid particles carry the
// SDK's pair weight min(w_i, w_j); terms against boundary particles carry w_i. With pressure_solver: dfsph the
// force pass keeps only the viscous terms (the pressure comes from dfsph.cpp's solves).
#include <algorithm>
#include <cmath>

#include "fluid.hpp"

namespace usph_fluid {

// ---- begin: pack positions and volumes -----------------------------------------------------------------------

void pack(const usph_pass_context& c) {
  Instance& in = instance(c);
  const double* v = usph::sdk::data(c, volume);
  // DFSPH's factor pass reads whether each neighbor takes part, and how, from one array: a solid is a boundary
  // moving with its own velocity, as in WCSPH.
  if (in.dfsph)
    for (int32_t i = c.begin; i < c.end; ++i)
      in.solver.role[size_t(i)] = is_boundary(c, i) || usph::sdk::weight(c, i) == 0.0 ? -v[i] : v[i];
  if (in.dfsph && in.solver.solids) {
    const size_t n = size_t(c.particle_count);
    for (size_t a = 0; a < 3; ++a)
      std::copy(c.position[a] + c.begin, c.position[a] + c.end, in.solver.begin_position.data() + a * n + c.begin);
  }
}

// ---- density: rho_i = rho0_i sum_j V_j W_ij (number density; boundary volumes after Akinci) ----------------------

namespace {

template <class G, uint32_t Type>
[[gnu::always_inline]] inline void density_impl(const usph_pass_context& c, const G& geometry) {
  const auto k = usph::sdk::kernel_of(c);
  usph::sdk::NeighborBlock<kBlock, false> b;
  alignas(64) double vol[kBlock];
  // Positions and volumes from the host's arrays: a cell's particles are contiguous, so a row's neighbors come in
  // runs and the loads stream (a packed copy cost 32 bytes per particle for no measurable speed).
  const double* volumes = usph::sdk::data(c, volume);
  const usph::sdk::ContextPositions positions{c};
  const double w0 = k.value(0.0);
  const double h2 = k.support_sq;
  for (int32_t i = c.begin; i < c.end; ++i) {
    if (usph::sdk::weight(c, i) == 0.0) continue;
    double sum = volumes[i] * w0;
    usph::sdk::for_each_neighbor_block(
        geometry, c, i, positions, b, [&](int q, int32_t j) USPH_ALWAYS_INLINE { vol[q] = volumes[j]; },
        [&](const usph::sdk::NeighborBlock<kBlock, false>& g, int count) USPH_ALWAYS_INLINE {
          double s = sum;
#pragma omp simd reduction(+ : s)
          for (int q = 0; q < count; ++q) {
            const bool inside = g.r2[q] < h2;
            const double W = k.template value_in_support<Type>(std::sqrt(inside ? g.r2[q] : 0.0) * k.inv_support);
            s += inside ? vol[q] * W : 0.0;
          }
          sum = s;
        });
    c.density[i] = usph::sdk::get(c, rest_density, i) * sum;
  }
}

template <uint32_t Type>
[[gnu::always_inline]] inline void density_for_kernel(const usph_pass_context& c) {
  usph::sdk::with_geometry(c, [&](const auto& g) USPH_ALWAYS_INLINE { density_impl<std::decay_t<decltype(g)>, Type>(c, g); });
}

}  // namespace

USPH_FLUID_CLONES void density(const usph_pass_context& c) {
  // DFSPH sums the density in its factor pass (dfsph.cpp), which gathers the same neighbors.
  if (instance(c).dfsph) return;
  c.kernel == USPH_KERNEL_WENDLAND_C2 ? density_for_kernel<USPH_KERNEL_WENDLAND_C2>(c)
                                      : density_for_kernel<USPH_KERNEL_CUBIC_SPLINE>(c);
}

// ---- state: Tait equation of state, pressure clamped at zero, and the per-neighbor terms of the force pass -------

void equation_of_state(const usph_pass_context& c) {
  Instance& in = instance(c);
  const double* v = usph::sdk::data(c, volume);
  const bool per_particle_av = !in.dfsph && !artificial_uniform(c);
  for (int32_t i = c.begin; i < c.end; ++i) {
    PackedState& s = in.state[size_t(i)];
    if (per_particle_av) in.artificial[size_t(i)] = 0.0;
    if (is_boundary(c, i)) {
      s.pressure_term = 0.0;
      s.mirror = 0.0;
      s.wall_pressure = 0.0;
      s.visc_volume = v[i];
      continue;
    }
    const double w = usph::sdk::weight(c, i);
    if (w == 0.0) {
      // A moving particle without fluid (a solid): a boundary to the fluid, moving with its own velocity.
      s.pressure_term = s.mirror = 0.0;
      s.wall_pressure = -1.0;  // no pressure of its own: the fluid particle's is mirrored
      s.visc_volume = v[i];
      continue;
    }
    double p = 0.0;
    // DFSPH writes its own pressure (dfsph.cpp); its particles take no Tait pressure and no artificial viscosity.
    const bool tait = w > 0.0 && !in.dfsph;
    if (tait) {
      const double rho0 = usph::sdk::get(c, rest_density, i);
      const double cs = sound_speed(c, i);
      const double gamma = usph::sdk::get(c, tait_gamma, i);
      const double ratio = c.density[i] / rho0;
      // Becker & Teschner 2007, eq. 7: p = B ((rho/rho0)^gamma - 1), B = rho0 c^2 / gamma; clamped at 0 so the
      // free surface does not attract (tensile instability).
      // gamma = 7 (the default) by multiplication: std::pow costs more than the rest of the pass.
      const double r2 = ratio * ratio, r4 = r2 * r2;
      const double powered = gamma == 7.0 ? r4 * r2 * ratio : std::pow(ratio, gamma);
      p = std::max(0.0, rho0 * cs * cs / gamma * (powered - 1.0));
      c.pressure[i] = p;
      if (per_particle_av) in.artificial[size_t(i)] = artificial_coefficient(c, i);
    }
    const double rho = c.density[i] > 0.0 ? c.density[i] : 1.0;
    // Solenthaler & Pajarola 2008: F_i = -sum_j (p_i/delta_i^2 + p_j/delta_j^2) grad W, delta = rho/m.
    s.pressure_term = p * c.mass[i] * c.mass[i] / (rho * rho);
    const double rho0 = usph::sdk::get(c, rest_density, i);
    s.mirror = tait ? rho0 * p * (1.0 / (rho * rho) + 1.0 / (rho0 * rho0)) : 0.0;
    s.visc_volume = c.mass[i] / rho;
    s.wall_pressure = -1.0;
  }
}

// ---- forces: symmetric pressure force, Morris 1997 viscosity, Akinci boundary pressure and friction, XSPH --------

namespace {

// The force pass's j-side data of one block, as arrays (about 6 KiB on the stack).
struct StateBlock {
  alignas(64) double vx[kBlock], vy[kBlock], vz[kBlock];
  alignas(64) double pressure_term[kBlock], mirror[kBlock], boundary_volume[kBlock], visc_volume[kBlock];
  alignas(64) double visc_nu[kBlock], nu_b2[kBlock], mass[kBlock], av[kBlock], weight[kBlock];
  alignas(64) double wall_pressure[kBlock];
};

// Per-particle sums of the force pass.
struct Sums {
  double ax = 0, ay = 0, az = 0, sx = 0, sy = 0, sz = 0;
};

// Pressure: false under DFSPH, whose force pass keeps the viscous terms only (its pressure, artificial viscosity and
// wall pressure are 0 there, so the terms dropped are exact zeros).
template <class G, bool Xsph, bool Pressure, uint32_t Type>
[[gnu::always_inline]] inline void forces_impl(const usph_pass_context& c, const G& geometry) {
  constexpr bool three = G::dims == 3;
  const auto k = usph::sdk::kernel_of(c);
  usph::sdk::NeighborBlock<kBlock> nb;
  StateBlock g;
  const Instance& in = instance(c);
  const PackedState* st = in.state.data();
  const double* volumes = usph::sdk::data(c, volume);
  const double* masses = c.mass;
  const double *vel0 = c.velocity[0], *vel1 = c.velocity[1], *vel2 = three ? c.velocity[2] : nullptr;
  const usph_real_view weights = c.weight;
  const usph_real_view nu_view = c.properties[viscosity.index], nu_b_view = c.properties[boundary_viscosity.index];
  // alpha h c: one value (0 under DFSPH), or the state stage's per-particle copy.
  const double av_uniform = in.dfsph ? 0.0 : artificial_coefficient(c, 0);
  const bool av_one = in.dfsph || artificial_uniform(c);
  const double* av_data = av_one ? &av_uniform : in.artificial.data();
  const int64_t av_stride = av_one ? 0 : 1;
  // The common case: nu, the boundary viscosity and alpha h c are one value each, written into the block once.
  const bool constants = av_one && nu_view.stride == 0 && nu_b_view.stride == 0;
  if (constants)
    for (int q = 0; q < kBlock; ++q) {
      g.av[q] = av_uniform;
      g.visc_nu[q] = nu_view.data[0];
      g.nu_b2[q] = 2.0 * nu_b_view.data[0];
    }
  const usph::sdk::ContextPositions positions{c};
  const double h = 0.5 * c.support;
  const double eps2 = 0.01 * h * h;
  const double h2 = k.support_sq, quarter_h2 = 0.25 * h2;
  double* dv[3] = {nullptr, nullptr, nullptr};
  if constexpr (Xsph)
    for (uint32_t a = 0; a < 3; ++a) dv[a] = usph::sdk::data(c, xsph_dv, a);
  for (int32_t i = c.begin; i < c.end; ++i) {
    const double w = usph::sdk::weight(c, i);
    if (is_boundary(c, i)) continue;
    const double vxi = vel0[i], vyi = vel1[i], vzi = three ? vel2[i] : 0.0;
    // A particle without fluid gathers only the reaction of its fluid neighbors' boundary terms: its own terms carry
    // zero weights, and its fluid properties may be stale or 0 (a set that never carried fluid), so they are made
    // finite (0 x inf would be NaN).
    const double rho_prop = usph::sdk::get(c, rest_density, i);
    const double rho0 = w > 0.0 || rho_prop > 0.0 ? rho_prop : 1.0;
    const double rho = w > 0.0 ? c.density[i] : rho0;
    const double m = c.mass[i];
    const double pr = in.dfsph ? 0.0 : c.pressure[i];
    // Pressure coefficients: fluid neighbors m_i p_i/rho_i^2 + term_j/m_i; a boundary share rho0 (p_i / rho_i^2 +
    // p_b / rho0^2) times psi_b = rho0 V_b (Akinci 2012, eq. 10), p_b a static wall's own pressure (Adami 2012) or
    // p_i mirrored where the neighbor has none (a moving solid: wall_pressure < 0).
    const double own = m * pr / (rho * rho);
    const double inv_m = 1.0 / m;
    const double own_wall = rho0 * pr / (rho * rho);
    const double inv_rho0 = 1.0 / rho0;
    const double nu = w != 0.0 ? usph::sdk::get(c, viscosity, i) : 0.0;
    const double nu_b2 = w > 0.0 ? 2.0 * usph::sdk::get(c, boundary_viscosity, i) : 0.0;
    const double inv_rho = 1.0 / rho;
    const double av = w > 0.0 && !in.dfsph ? av_data[int64_t(i) * av_stride] : 0.0;
    const double own_volume = volumes[i];
    Sums t;
    // Gather the j-side data of a block into arrays, then a loop without indirect access computes the pair
    // terms, which the compiler vectorizes (the order of the sums is fixed per build).
    // Straight copies, no selects: a term of a boundary's or solid's mass, weight, viscosity or alpha h c carries
    // its pair weight, 0 (PackedState above).
    auto gather = [&](int q, int32_t j) USPH_ALWAYS_INLINE {
      const PackedState& sj = st[j];
      g.vx[q] = vxi - vel0[j];
      g.vy[q] = vyi - vel1[j];
      if constexpr (three) g.vz[q] = vzi - vel2[j];
      if constexpr (Pressure) {
        g.pressure_term[q] = sj.pressure_term;
        g.mirror[q] = sj.mirror;
        g.wall_pressure[q] = sj.wall_pressure;
      }
      g.boundary_volume[q] = volumes[j];
      g.visc_volume[q] = sj.visc_volume;
      if (!constants) {
        g.av[q] = av_data[int64_t(j) * av_stride];
        g.visc_nu[q] = nu_view.data[int64_t(j) * nu_view.stride];
        g.nu_b2[q] = 2.0 * nu_b_view.data[int64_t(j) * nu_b_view.stride];
      }
      g.mass[q] = masses[j];
      g.weight[q] = weights.data[int64_t(j) * weights.stride];
    };
    auto compute = [&](const usph::sdk::NeighborBlock<kBlock>& b, int count) USPH_ALWAYS_INLINE {
      // Locals seeded with the running sums (a reduction cannot name a captured variable).
      double ax = t.ax, ay = t.ay, az = t.az, sx = t.sx, sy = t.sy, sz = t.sz;
#pragma omp simd reduction(+ : ax, ay, az, sx, sy, sz)
      for (int q = 0; q < count; ++q) {
        const double dx = b.dx[q], dy = b.dy[q], dz = three ? b.dz[q] : 0.0;
        const double r2_pair = b.r2[q];
        // Coincident particles exert no pressure or viscous force (grad W = 0) and would divide by zero; such
        // pairs (and any beyond the support) get a harmless r and a zero factor.
        const bool inside = r2_pair < h2 && r2_pair > 0.0;
        const double r2 = inside ? r2_pair : quarter_h2;
        const double r = std::sqrt(r2);
        // One division for both reciprocals: X = 1 / (r (r^2 + eps^2)).
        const double X = 1.0 / (r * (r2 + eps2));
        const double inv_den = X * r;
        // grad W = f * (dx, dy, dz)
        const double f =
            inside ? k.template derivative_over_r_in_support<Type>(r * k.inv_support, X * (r2 + eps2)) : 0.0;
        // The pair weight of fluid-fluid terms; the rest of each side's weight faces the other as a boundary
        // (Akinci 2012), moving with its velocity: wb = w_i - w_ij against j, and j's share wr = w_j - w_ij
        // against i, whose reaction i gathers (m_j / m_i times j's term), so momentum is conserved.
        const double wij = usph::sdk::pair_weight(w, g.weight[q]);
        const double wb = w - wij;
        const double wr = (g.weight[q] - wij) * g.mass[q] * inv_m * own_volume;
        const double vb = g.boundary_volume[q];
        const double vv = g.visc_volume[q];
        // Morris et al. 1997, eq. 8 with mu = rho nu: m_j (nu_i / rho_j + nu_j / rho_i) (x_ij . grad W) /
        // (r^2 + 0.01 h^2) v_ij, symmetric in i and j so that momentum is conserved; boundaries: 2 nu_b V_b.
        const double visc_coef = wij * (nu * vv + g.visc_nu[q] * g.mass[q] * inv_rho) + wb * nu_b2 * vb + wr * g.nu_b2[q];
        const double visc = visc_coef * f * r2 * inv_den;
        const double vx = g.vx[q], vy = g.vy[q], vz = three ? g.vz[q] : 0.0;
        if constexpr (Pressure) {
          const double against = own_wall + (g.wall_pressure[q] >= 0.0 ? g.wall_pressure[q] : pr) * inv_rho0;
          const double press = wij * (own + g.pressure_term[q] * inv_m) + wb * vb * against + wr * g.mirror[q];
          const double vdotx = three ? vx * dx + vy * dy + vz * dz : vx * dx + vy * dy;
          // a_i -= m_j Pi_ij grad W, Pi_ij = -alpha h c_avg v.x / (rho_avg (r^2 + eps h^2)) for approaching pairs,
          // with 1 / rho_avg taken as the mean of 1/rho_i and 1/rho_j (symmetric, no division per pair).
          const double art_coef =
              wij * 0.25 * (av + g.av[q]) * (g.mass[q] * inv_rho + vv) + wb * av * vb + wr * g.av[q];
          const double artificial = art_coef * std::min(vdotx, 0.0) * inv_den * f;
          ax += (artificial - press * f) * dx + visc * vx;
          ay += (artificial - press * f) * dy + visc * vy;
          if constexpr (three) az += (artificial - press * f) * dz + visc * vz;
        } else {
          ax += visc * vx;
          ay += visc * vy;
          if constexpr (three) az += visc * vz;
        }
        if constexpr (Xsph) {
          // Monaghan 1989: v_i += eps sum_j m_j (1/rho)_avg (v_j - v_i) W_ij over fluid neighbors, with the pair
          // mean of 1/rho as in the artificial viscosity, so that the correction conserves momentum.
          const double wv =
              inside ? wij * 0.5 * (g.mass[q] * inv_rho + vv) * k.template value_in_support<Type>(r * k.inv_support)
                     : 0.0;
          sx -= wv * vx;
          sy -= wv * vy;
          if constexpr (three) sz -= wv * vz;
        }
      }
      t = Sums{ax, ay, az, sx, sy, sz};
    };
    usph::sdk::for_each_neighbor_block(geometry, c, i, positions, nb, gather, compute);
    c.acceleration[0][i] += t.ax;
    c.acceleration[1][i] += t.ay;
    if constexpr (three) c.acceleration[2][i] += t.az;
    if constexpr (Xsph) {
      const double e = usph::sdk::get(c, xsph, i);
      dv[0][i] = e * t.sx;
      dv[1][i] = e * t.sy;
      dv[2][i] = e * t.sz;
    }
  }
}

template <uint32_t Type>
[[gnu::always_inline]] inline void forces_for_kernel(const usph_pass_context& c) {
  const bool x = xsph_on(c);
  usph::sdk::with_geometry(c, [&](const auto& geometry) USPH_ALWAYS_INLINE {
    using G = std::decay_t<decltype(geometry)>;
    // DFSPH's viscous-only loop for its common case (no XSPH, no periodic axis), compiled only there to keep the
    // build short; elsewhere DFSPH runs the full loop, whose pressure terms are exact zeros for it.
    if constexpr (!G::periodic)
      if (instance(c).dfsph && !x) return forces_impl<G, false, false, Type>(c, geometry);
    x ? forces_impl<G, true, true, Type>(c, geometry) : forces_impl<G, false, true, Type>(c, geometry);
  });
}

}  // namespace

USPH_FLUID_CLONES void forces(const usph_pass_context& c) {
  c.kernel == USPH_KERNEL_WENDLAND_C2 ? forces_for_kernel<USPH_KERNEL_WENDLAND_C2>(c)
                                      : forces_for_kernel<USPH_KERNEL_CUBIC_SPLINE>(c);
}

// ---- integrate: apply the XSPH correction after the host's update ---------------------------------------------

void apply_xsph(const usph_pass_context& c) {
  if (!xsph_on(c)) return;
  for (uint32_t a = 0; a < c.dimensions; ++a) {
    const double* dv = usph::sdk::data(c, xsph_dv, a);
    for (int32_t i = c.begin; i < c.end; ++i)
      if (usph::sdk::weight(c, i) > 0.0 && !is_boundary(c, i)) c.velocity[a][i] += dv[i];
  }
}

}  // namespace usph_fluid
