// control: the descriptor. The method is in coverage.cpp and steering.cpp; README.md has the equations, parameters
// and failure modes.
#include "control.hpp"

namespace usph_control {
namespace {

constexpr usph_pass_desc passes[] = {
    usph::sdk::pass("coverage", USPH_PASS_PAIR, USPH_STAGE_DENSITY, &usph::sdk::kernel<&coverage_pass>),
    usph::sdk::pass("steering", USPH_PASS_PAIR, USPH_STAGE_FORCES, &usph::sdk::kernel<&steering_pass>),
};

constexpr usph_behavior_desc make_control() {
  usph_behavior_desc d = usph::sdk::behavior(
      "control", "1.0.0",
      "Control particles after Thuerey, Keiser, Pauly & Ruede 2006 (SCA, 'Detail-preserving fluid control'), as in "
      "Blender's El'Beem: the particles carrying it steer every particle of other non-boundary sets within "
      "radius x H (the host's wide list): attraction alpha sum_j w_j a_j e_ij normalised by s = sum_j w_j a_j f(q), "
      "switched off by the coverage a_j = clamp(1 - rho_j / (0.9 N)) of fluid around each control particle; a "
      "velocity force blending the fluid's low-passed velocity towards the control particles' at the rate "
      "velocity_influence per 10 ms, keeping the detail unless detail_damping > 0; optional gravity shielding inside "
      "the controlled volume. Failure modes: a pull too strong (over about 3 g) clumps fluid at the control "
      "particles and rings; fluid out of every control particle's reach is not pulled back; control particles "
      "take no volume only where the scene keeps them out of the fluid's neighbor lists (interacts_with).",
      properties, channels, passes);
  d.wide_support_factor = max_radius;
  return d;
}

constexpr usph_behavior_desc control = make_control();
const usph_behavior_desc* const behaviors[] = {&control};
constexpr usph_library_desc library = usph::sdk::library("usph-control", "1.0.0", behaviors);

}  // namespace
}  // namespace usph_control

const usph_library_desc* usph_control_entry(uint32_t, uint32_t, const usph_host_api*) { return &usph_control::library; }
USPH_PLUGIN_ENTRY(usph_control_entry)
USPH_ADVERTISE_BEHAVIOR(usph_control_entry, control)
