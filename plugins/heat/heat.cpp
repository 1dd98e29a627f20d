// heat: the descriptor, its time-step limit and its passes (conduction.cpp). See README.md for the method, the
// parameters and the failure modes.
#include <algorithm>
#include <limits>

#include "heat.hpp"

namespace usph_heat {
namespace {

// Explicit diffusion limit dt <= 0.1 rho c h^2 / k (Cleary & Monaghan 1999, sec. 4), h = H/2 the smoothing length.
double max_dt(const usph_pass_context& c) {
  const double h = 0.5 * c.support;
  double dt = std::numeric_limits<double>::infinity();
  for (int32_t i = 0; i < c.particle_count; ++i) {
    if (usph::sdk::weight(c, i) == 0.0) continue;
    const double k = usph::sdk::get(c, conductivity, i);
    if (k > 0.0) dt = std::min(dt, 0.1 * heat_density(c, i) * usph::sdk::get(c, heat_capacity, i) * h * h / k);
  }
  return dt;
}

constexpr usph_pass_desc passes[] = {
    usph::sdk::pass("initial_temperature", USPH_PASS_PARTICLE, USPH_STAGE_SETUP,
                    &usph::sdk::kernel<&initial_state>),
    usph::sdk::pass("conduction", USPH_PASS_PAIR, USPH_STAGE_FORCES, &usph::sdk::kernel<&conduction_rate>),
    usph::sdk::pass("update_temperature", USPH_PASS_PARTICLE, USPH_STAGE_END, &usph::sdk::kernel<&update_temperature>),
};

constexpr usph_behavior_desc make_heat() {
  usph_behavior_desc d = usph::sdk::behavior(
      "heat", "1.0.0",
      "Heat conduction after Cleary & Monaghan 1999 (J. Comput. Phys. 148, eq. 22 with the harmonic mean of "
      "conductivities, eq. 24): c_i dT_i/dt = sum_j m_j 4 k_i k_j / (rho_i rho_j (k_i + k_j)) (T_i - T_j) "
      "x_ij.grad W_ij / (r^2 + 0.01 h^2), h = H/2,, over every neighbor that carries heat, whatever its other behaviors. Energy "
      "sum m c T is conserved to rounding between pairs; fixed_temperature holds a source. Explicit Euler with "
      "dt <= 0.1 rho c h^2 / k. Failure modes: the diffusion limit makes high conductivity expensive (dt ~ d^2); "
      "no convection to air and no latent heat.",
      properties, channels, passes);
  d.max_dt = &usph::sdk::max_dt<&max_dt>;
  // ABI 1.4: emitted particles start at the instance's initial (or fixed) temperature, as setup gives the others.
  d.particles_added = &usph::sdk::kernel<&initial_state>;
  return d;
}

constexpr usph_behavior_desc heat = make_heat();
const usph_behavior_desc* const behaviors[] = {&heat};
constexpr usph_library_desc library = usph::sdk::library("usph-heat", "1.0.0", behaviors);

}  // namespace
}  // namespace usph_heat

const usph_library_desc* usph_heat_entry(uint32_t, uint32_t, const usph_host_api*) { return &usph_heat::library; }
USPH_PLUGIN_ENTRY(usph_heat_entry)
USPH_ADVERTISE_BEHAVIOR(usph_heat_entry, heat)
