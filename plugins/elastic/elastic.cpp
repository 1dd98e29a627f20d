// elastic: the descriptor, the begin-stage hook (rest_shape.cpp) and the time-step limit. The method is in
// corotated.cpp and plasticity.cpp; README.md has the equations, parameters and failure modes.
#include <algorithm>
#include <cmath>
#include <limits>

#include "elastic.hpp"

namespace usph_elastic {
namespace {

// Setup captures the first rest neighborhoods from the setup lists; begin handles later transitions; integrate
// damps motion relative to each body's rigid motion.
void stage_hook(const usph_pass_context& ctx, uint32_t stage) {
  if (stage == USPH_STAGE_INTEGRATE)
    damp_relative_motion(ctx);
  else
    update_rest_shape(ctx);
}

// Explicit limits: dt <= courant h / c with the P-wave speed c = sqrt((lambda + 2 mu) / rho) = sqrt((K + 4G/3) / rho),
// and, with Kelvin-Voigt damping (a viscosity tau c^2), dt <= 0.125 h^2 / (tau c^2) as for a fluid's viscosity.
// `damping` is applied as an exact exponential decay: it limits no step.
double max_dt(const usph_pass_context& ctx) {
  const double h = 0.5 * ctx.support;
  double dt = std::numeric_limits<double>::infinity();
  for (int32_t i = 0; i < ctx.particle_count; ++i) {
    if (usph::sdk::weight(ctx, i) == 0.0) continue;
    const Lame m = lame(ctx, i);
    const double c2 = (m.lambda + 2.0 * m.mu) / usph::sdk::get(ctx, rest_density, i);
    dt = std::min(dt, ctx.courant * h / std::sqrt(c2));
    if (const double tau = usph::sdk::get(ctx, kelvin_voigt_time, i); tau > 0.0) dt = std::min(dt, 0.125 * h * h / (tau * c2));
  }
  return dt;
}

constexpr usph_pass_desc passes[] = {
    // Particle passes: they sum over bonds, not over neighbor lists, so a scene of solids pays for no lists.
    usph::sdk::pass("deformation", USPH_PASS_PARTICLE, USPH_STAGE_DENSITY, &usph::sdk::kernel<&deformation_pass>),
    usph::sdk::pass("elastic_forces", USPH_PASS_PARTICLE, USPH_STAGE_FORCES, &usph::sdk::kernel<&force_pass>),
    usph::sdk::pass("plastic_flow", USPH_PASS_PARTICLE, USPH_STAGE_END, &usph::sdk::kernel<&plastic_flow_pass>),
};

constexpr usph_behavior_desc make_elastic() {
  usph_behavior_desc d = usph::sdk::behavior(
      "elastic", "1.0.0",
      "Corotated SPH elasticity (Becker, Ihmsen & Teschner 2009) over a rest neighborhood captured when the elastic "
      "weight rises above 0 and dropped when it falls to 0 (Lenaerts & Dutre 2009), total-Lagrangian with the "
      "corrected kernel gradient (Bonet & Lok 1999): F = sum V0_j x_ij (L grad W0)^T, F = R S, "
      "sigma = 2 mu eps + lambda tr(eps) I on eps = S - I - eps_p, P = R sigma, f_i = sum V0_i V0_j "
      "(w_i P_i L_i grad W0_ij - w_j P_j L_j grad W0_ji), each stress weighted by its owner's weight; hourglass control after Ganzenmueller 2015 (eq. 24); von Mises "
      "plasticity after Mueller et al. 2004; damping of motion relative to each body's rigid motion, or Kelvin-Voigt. dt <= courant h / c, "
      "c = sqrt((K + 4G/3)/rho). Failure modes: no contact of its own (give the set the contact behavior); "
      "large tension with few bonds per particle shows zero-energy modes unless hourglass_control is raised.",
      properties, channels, passes);
  d.hook_stages = 1u << USPH_STAGE_SETUP | 1u << USPH_STAGE_BEGIN | 1u << USPH_STAGE_INTEGRATE;
  d.stage_hook = &usph::sdk::hook<&stage_hook>;
  d.max_dt = &usph::sdk::max_dt<&max_dt>;
  d.create = &usph::sdk::create_state<Instance>;
  d.destroy = &usph::sdk::destroy_state<Instance>;
  d.save_state = &usph::sdk::save_state<Instance>;
  d.load_state = &usph::sdk::load_state<Instance>;
  return d;
}

constexpr usph_behavior_desc elastic = make_elastic();
const usph_behavior_desc* const behaviors[] = {&elastic};
constexpr usph_library_desc library = usph::sdk::library("usph-elastic", "1.0.0", behaviors);

}  // namespace
}  // namespace usph_elastic

const usph_library_desc* usph_elastic_entry(uint32_t, uint32_t, const usph_host_api*) { return &usph_elastic::library; }
USPH_PLUGIN_ENTRY(usph_elastic_entry)
USPH_ADVERTISE_BEHAVIOR(usph_elastic_entry, elastic)
