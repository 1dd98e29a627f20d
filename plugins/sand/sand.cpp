// sand: the descriptor and the time-step limit. The method is in drucker_prager.cpp; README.md has the equations,
// parameters and failure modes.
#include <algorithm>
#include <cmath>
#include <limits>

#include "sand.hpp"

namespace usph_sand {
namespace {

// The shear wave: dt <= courant h / sqrt(G / rho), h = H/2 (the pressure's sound speed is the fluid's limit).
double max_dt(const usph_pass_context& ctx) {
  const double h = 0.5 * ctx.support;
  double dt = std::numeric_limits<double>::infinity();
  for (int32_t i = 0; i < ctx.particle_count; ++i) {
    if (usph::sdk::weight(ctx, i) == 0.0) continue;
    const double c = std::sqrt(usph::sdk::get(ctx, shear_modulus, i) / usph::sdk::get(ctx, rest_density, i));
    dt = std::min(dt, ctx.courant * h / c);
  }
  return dt;
}

// The velocity gradient runs in the end stage, before the stress update of the same chunk, at the step's new
// velocities: s^{n+1} from v^{n+1} is symplectic Euler for the pair (v, s); from v^n (the state stage, sand 1.0.0)
// it was forward Euler, which amplifies every elastic wave by sqrt(1 + (omega dt)^2) a step (README, "Time stepping").
constexpr usph_pass_desc passes[] = {
    usph::sdk::pass("granular_stress", USPH_PASS_PAIR, USPH_STAGE_FORCES, &usph::sdk::kernel<&stress_force_pass>),
    usph::sdk::pass("velocity_gradient", USPH_PASS_PAIR, USPH_STAGE_END, &usph::sdk::kernel<&velocity_gradient_pass>),
    usph::sdk::pass("drucker_prager", USPH_PASS_PARTICLE, USPH_STAGE_END, &usph::sdk::kernel<&stress_update_pass>),
};

constexpr usph_behavior_desc make_sand() {
  usph_behavior_desc d = usph::sdk::behavior(
      "sand", "1.2.0",
      "Granular flow as an SPH continuum: Drucker-Prager elasto-plasticity on the deviatoric stress (Bui, Fukagawa, "
      "Sako & Ohno 2008; the shear-stress update of SPHinXsys) with the pressure of the fluid behavior on the same "
      "particle: s += dt (2G dev D + s Omega^T + Omega s), returned onto sqrt(J2) <= 3 alpha p + k, alpha = "
      "tan phi / sqrt(9 + 12 tan^2 phi), k = 3c / sqrt(9 + 12 tan^2 phi); a_i += sum m_j (s_i/rho_i^2 + "
      "s_j/rho_j^2) grad W, static boundaries mirror the particle's stress (rough walls). A sand set must also carry "
      "fluid (the pressure). dt <= courant h / sqrt(G/rho). Failure modes: tensile cracking at free surfaces "
      "(p is clamped at 0); WCSPH pressure noise makes the friction noisy.",
      properties, channels, passes);
  d.max_dt = &usph::sdk::max_dt<&max_dt>;
  return d;
}

constexpr usph_behavior_desc sand = make_sand();
const usph_behavior_desc* const behaviors[] = {&sand};
constexpr usph_library_desc library = usph::sdk::library("usph-sand", "1.2.0", behaviors);

}  // namespace
}  // namespace usph_sand

const usph_library_desc* usph_sand_entry(uint32_t, uint32_t, const usph_host_api*) { return &usph_sand::library; }
USPH_PLUGIN_ENTRY(usph_sand_entry)
USPH_ADVERTISE_BEHAVIOR(usph_sand_entry, sand)
