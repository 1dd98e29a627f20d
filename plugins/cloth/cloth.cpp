// cloth: the descriptor, the setup and begin hooks (rest_shape.cpp) and the time-step limit. The forces are in
// springs.cpp; README.md has the equations, parameters and failure modes.
#include <algorithm>
#include <cmath>
#include <limits>

#include "cloth.hpp"

namespace usph_cloth {
namespace {

void stage_hook(const usph_pass_context& ctx, uint32_t) { update_rest_shape(ctx); }

// Explicit limit of symplectic Euler on the springs: dt <= cfl 2 / (omega (sqrt(1 + zeta^2) + zeta)), omega^2 a
// Gershgorin bound of the particle's row of M^-1 K (stretch: 2 sum_j w k_ij; bending: 2 S_i (w_i kb_i |s_i| +
// sum_j w_j kb_j |c_ji|), S_i = sum_j |c_ij|), zeta = tau omega_stretch / 2 from the Kelvin-Voigt time.
double max_dt(const usph_pass_context& ctx) {
  const auto B = usph::sdk::data(ctx, bonds);
  const auto R = usph::sdk::data(ctx, bond_rest);
  const int32_t* cloth = usph::sdk::data(ctx, state);
  const Constants cst(ctx);
  double dt = std::numeric_limits<double>::infinity();
  for (int32_t i = 0; i < ctx.particle_count; ++i) {
    const double wi = usph::sdk::weight(ctx, i);
    if (wi == 0.0 || !cloth[i] || usph::sdk::pinned(ctx, i)) continue;
    double springs = 0.0, s = 0.0, S = 0.0, reach = 0.0;
    for (int32_t e = B.begin(i); e < B.end(i); ++e) {
      const int32_t j = B.at()[e];
      springs += usph::sdk::pair_weight(wi, usph::sdk::weight(ctx, j)) * cst.spring(ctx, i, j, R.at(rest_length)[e]);
      s += R.at(own_coefficient)[e], S += std::abs(R.at(own_coefficient)[e]);
      reach += usph::sdk::weight(ctx, j) * cst.bending(ctx, j) * std::abs(R.at(other_coefficient)[e]);
    }
    reach += wi * cst.bending(ctx, i) * std::abs(s);
    const double stretch2 = 2.0 * springs / ctx.mass[i];
    const double omega = std::sqrt(stretch2 + 2.0 * S * reach / ctx.mass[i]);
    if (omega == 0.0) continue;
    const double zeta = 0.5 * usph::sdk::get(ctx, damping, i) * std::sqrt(stretch2);
    dt = std::min(dt, ctx.courant * 2.0 / (omega * (std::sqrt(1.0 + zeta * zeta) + zeta)));
  }
  return dt;
}

constexpr usph_pass_desc passes[] = {
    // Particle passes over bonds, not neighbor lists: a sheet in air pays for no lists.
    usph::sdk::pass("cloth_laplacian", USPH_PASS_PARTICLE, USPH_STAGE_DENSITY, &usph::sdk::kernel<&laplacian_pass>),
    usph::sdk::pass("cloth_forces", USPH_PASS_PARTICLE, USPH_STAGE_FORCES, &usph::sdk::kernel<&force_pass>),
    usph::sdk::pass("cloth_air_drag", USPH_PASS_PARTICLE, USPH_STAGE_INTEGRATE, &usph::sdk::kernel<&drag_pass>),
};

constexpr usph_behavior_desc make_cloth() {
  usph_behavior_desc d = usph::sdk::behavior(
      "cloth", "1.0.0",
      "Cloth as springs to a rest neighborhood captured when the cloth weight rises above 0 (Lenaerts & Dutre 2009, "
      "sec. 4: the elastic model without the orientation of the reference neighbors; Provot 1995 springs): "
      "f_i = sum_j w_ij k_ij [(r - l0) + tau (v_j - v_i).n] n, k_ij = Y kappa W(l0) with kappa from the rest lattice so "
      "that the sheet's uniaxial stiffness is Y (stretch_stiffness); bending E = sum 1/2 B A |Delta x|^2 on a "
      "linear-precision Laplacian Delta x_i = sum_j c_ij (x_j - x_i) of the rest neighborhood (a particle form of "
      "Bergou et al. 2006's quadratic bending; flat rest shape); linear air drag as an exact decay. dt <= cfl 2 / omega "
      "from a Gershgorin bound. Failure modes: no self-collision; a stiff sheet needs small steps (no implicit "
      "solve, no strain limiting); fluid passes a one-particle sheet where its pressure is too low to hold it.",
      properties, channels, passes);
  d.hook_stages = 1u << USPH_STAGE_SETUP | 1u << USPH_STAGE_BEGIN;
  d.stage_hook = &usph::sdk::hook<&stage_hook>;
  d.max_dt = &usph::sdk::max_dt<&max_dt>;
  d.create = &usph::sdk::create_state<Instance>;
  d.destroy = &usph::sdk::destroy_state<Instance>;
  d.save_state = &usph::sdk::save_state<Instance>;
  d.load_state = &usph::sdk::load_state<Instance>;
  return d;
}

constexpr usph_behavior_desc cloth = make_cloth();
const usph_behavior_desc* const behaviors[] = {&cloth};
constexpr usph_library_desc library = usph::sdk::library("usph-cloth", "1.0.0", behaviors);

}  // namespace
}  // namespace usph_cloth

const usph_library_desc* usph_cloth_entry(uint32_t, uint32_t, const usph_host_api*) { return &usph_cloth::library; }
USPH_PLUGIN_ENTRY(usph_cloth_entry)
USPH_ADVERTISE_BEHAVIOR(usph_cloth_entry, cloth)
