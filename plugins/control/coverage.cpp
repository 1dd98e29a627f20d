// Per control particle j (density stage, over the wide list): how much fluid is around it, and how it moves
// (Thuerey et al. 2006, sec. 4; El'Beem's prepareControl):
//   rho_j = sum_i f(q_ij) V_i / d^D,   q = |x_i - c_j| / R_j,   a_j = clamp(1 - rho_j / (0.9 N), 0, 1)
//   vbar_j = sum_i f(q_ij) v_i / sum_i f(q_ij)                     (the low-pass fluid velocity at j)
// with N the falloff's integral over a full neighborhood (full_coverage), V_i = m_i / rest_density_i, over the
// particles in reach that forces move (pinned and kinematic ones are skipped). a_j = 1:
// empty, pulling; 0: filled, switched off. A negative attraction (avoidance) keeps a_j = 1, as El'Beem does.
#include <algorithm>
#include <cmath>

#include "control.hpp"

namespace usph_control {

void coverage_pass(const usph_pass_context& ctx) {
  double* a = usph::sdk::data(ctx, coverage);
  double* vb[3] = {usph::sdk::data(ctx, fluid_velocity, 0), usph::sdk::data(ctx, fluid_velocity, 1),
                   usph::sdk::data(ctx, fluid_velocity, 2)};
  const double lattice = std::pow(ctx.spacing, double(ctx.dimensions));
  for (int32_t j = ctx.begin; j < ctx.end; ++j) {
    a[j] = 0.0;
    for (int c = 0; c < 3; ++c) vb[c][j] = 0.0;
    if (usph::sdk::weight(ctx, j) == 0.0 || !ctx.wide_neighbor_offsets) continue;
    const double R = usph::sdk::get(ctx, radius, j) * ctx.support;
    double rho = 0.0, fsum = 0.0, fv[3] = {0.0, 0.0, 0.0};
    for (int32_t e = ctx.wide_neighbor_offsets[j]; e < ctx.wide_neighbor_offsets[j + 1]; ++e) {
      const int32_t i = ctx.wide_neighbors[e];
      // A pinned or kinematic particle (a dancer's body) is no fluid to fill the shape with.
      if (usph::sdk::pinned(ctx, i)) continue;
      double r2 = 0.0;
      for (uint32_t c = 0; c < ctx.dimensions; ++c) r2 += usph::sdk::delta(ctx, int(c), i, j) * usph::sdk::delta(ctx, int(c), i, j);
      const double f = falloff(std::sqrt(r2) / R);
      if (f == 0.0) continue;
      const double volume = std::isfinite(ctx.rest_density[i]) && ctx.rest_density[i] > 0.0 ? ctx.mass[i] / ctx.rest_density[i] : lattice;
      rho += f * volume / lattice;
      fsum += f;
      for (uint32_t c = 0; c < ctx.dimensions; ++c) fv[c] += f * ctx.velocity[c][i];
    }
    a[j] = usph::sdk::get(ctx, attraction, j) < 0.0 ? 1.0 : std::clamp(1.0 - rho / (full_share * full_coverage(ctx, R)), 0.0, 1.0);
    if (fsum > 0.0)
      for (uint32_t c = 0; c < ctx.dimensions; ++c) vb[c][j] = fv[c] / fsum;
  }
}

}  // namespace usph_control
