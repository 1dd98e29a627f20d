// control: control particles after Thuerey, Keiser, Pauly & Ruede 2006 ("Detail-preserving fluid control", SCA),
// in the form of Blender's El'Beem (attraction with a coverage switch-off, a velocity force on low-pass filtered
// velocities). Tables and handles shared by control.cpp (descriptor), coverage.cpp (per control particle) and
// steering.cpp (per steered particle). Both passes gather over the host's wide list (ABI 1.4): pairs of a control
// particle and a particle of another non-boundary set, closer than wide_support_factor x H.
#pragma once

#include <cmath>

#include <usph/sdk.hpp>

namespace usph_control {

inline constexpr uint32_t per_particle = USPH_PROP_ANIMATABLE | USPH_PROP_PER_PARTICLE;

// The largest radius, as a multiple of the support: the paper's "double support range".
inline constexpr double max_radius = 2.0;

inline constexpr usph_property_desc properties[] = {
    usph::sdk::real_property("attraction", "alpha: pull towards the control particles that still lack fluid (an "
                             "acceleration; negative repels)", "m/s^2", 19.62, -1000.0, 1000.0, per_particle),
    usph::sdk::real_property("velocity_influence", "beta: share of the gap between the control particles' velocity "
                             "and the fluid's low-passed velocity closed per 10 ms", "1", 0.2, 0.0, 1.0, per_particle),
    usph::sdk::real_property("detail_damping", "gamma: 0 steers only the low-passed fluid velocity and keeps its "
                             "detail (the paper's point); 1 also relaxes the detail, like a strong viscosity", "1", 0.0,
                             0.0, 1.0, per_particle),
    usph::sdk::real_property("radius", "R: reach of a control particle, as a multiple of the support H (at most 2, "
                             "the wide list's radius)", "1", 2.0, 0.5, max_radius, USPH_PROP_PER_PARTICLE),
    usph::sdk::vec3_property("gravity_shielding", "the gravity to cancel on fluid inside the controlled volume, by the "
                             "share min(1, sum_j w_j f(q_ij)), so that the attraction need not hold the shape up "
                             "(El'Beem); give the scene's g; 0: none", "m/s^2", 0.0, 0.0, 0.0, -1000.0, 1000.0,
                             USPH_PROP_ANIMATABLE),
};
inline constexpr auto attraction = usph::sdk::scalar_handle(properties, "attraction");
inline constexpr auto velocity_influence = usph::sdk::scalar_handle(properties, "velocity_influence");
inline constexpr auto detail_damping = usph::sdk::scalar_handle(properties, "detail_damping");
inline constexpr auto radius = usph::sdk::scalar_handle(properties, "radius");
inline constexpr auto shielding = usph::sdk::vec3_handle(properties, "gravity_shielding");

inline constexpr usph_channel_desc channels[] = {
    usph::sdk::channel("control_coverage", "a_j, per control particle: 1 with no fluid around (pulling), 0 when its "
                       "neighborhood is filled (switched off)", "1", USPH_CHANNEL_REAL, 1, 0u),
    usph::sdk::channel("control_fluid_velocity", "per control particle: the fluid's low-passed velocity around it",
                       "m/s", USPH_CHANNEL_REAL, 3, USPH_CHANNEL_NO_OUTPUT),
    usph::sdk::channel("control_influence", "per steered particle: sum_j w_j f(q_ij), how far inside the controlled "
                       "volume it is (0 outside every control particle's reach)", "1", USPH_CHANNEL_REAL, 1, 0u),
};
inline constexpr auto coverage = usph::sdk::channel_handle<usph_real>(channels, "control_coverage");
inline constexpr auto fluid_velocity = usph::sdk::channel_handle<usph_real>(channels, "control_fluid_velocity");
inline constexpr auto influence = usph::sdk::channel_handle<usph_real>(channels, "control_influence");

// El'Beem's falloff: 1 inside half the radius, then linear to 0 at the radius.
inline double falloff(double q) { return q < 0.5 ? 1.0 : (q < 1.0 ? 2.0 * (1.0 - q) : 0.0); }

// Integral of the falloff over a full neighborhood of radius R, in particles at spacing d: 0.625 pi R^3 / d^3 in 3D,
// (7/12) pi R^2 / d^2 in 2D.
inline double full_coverage(const usph_pass_context& ctx, double R) {
  const double q = R / ctx.spacing;
  return ctx.dimensions == 3 ? 0.625 * M_PI * q * q * q : (7.0 / 12.0) * M_PI * q * q;
}

// The coverage at which the pull switches off entirely: 90 % of a full neighborhood.
inline constexpr double full_share = 0.9;

void coverage_pass(const usph_pass_context& ctx);
void steering_pass(const usph_pass_context& ctx);

}  // namespace usph_control
