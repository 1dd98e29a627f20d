// sand: granular material as an SPH continuum, Drucker-Prager elasto-plasticity on the deviatoric stress with the
// pressure shared with the fluid (methods-round2 sec. 2.5: the shear-stress update of SPHinXsys's
// GeneralContinuum with the return mapping of Bui, Fukagawa, Sako & Ohno 2008, IJNAMG 32:1537). A sand set carries
// the fluid behavior too: the fluid gives the pressure p (its equation of state), sand adds the deviatoric stress s,
// so that sigma = -p I + s, and a particle fading sand -> water keeps one pressure field. Tables and handles shared
// by sand.cpp (descriptor, time step) and drucker_prager.cpp (velocity gradient, stress update, forces).
#pragma once

#include <cmath>

#include <Eigen/Dense>
#include <usph/sdk.hpp>

namespace usph_sand {

inline constexpr uint32_t per_particle = USPH_PROP_ANIMATABLE | USPH_PROP_PER_PARTICLE;

inline constexpr usph_property_desc properties[] = {
    usph::sdk::real_property("friction_angle", "internal friction angle phi of the Drucker-Prager cone fitted to "
                             "Mohr-Coulomb in plane strain: a pile's slope stands up to about phi", "deg", 30.0, 0.0,
                             89.99, per_particle),
    usph::sdk::real_property("cohesion", "cohesion c: shear strength at zero pressure (0: dry sand)", "Pa", 0.0, 0.0,
                             1.0e7, per_particle),
    usph::sdk::real_property("rest_density", "bulk density of the granular material: sets the particle mass",
                             "kg/m^3", 1500.0, 1.0, 1.0e5, USPH_PROP_PER_PARTICLE),
    usph::sdk::real_property("shear_modulus", "elastic shear modulus G inside the yield cone; runout is insensitive "
                             "to it while rho g H / G is small, and it sets dt <= courant h / sqrt(G / rho)", "Pa",
                             4.0e5, 1.0, 1.0e9, USPH_PROP_PER_PARTICLE),
    usph::sdk::real_property("wall_friction_angle", "friction angle against static boundaries; absent: the sand's "
                             "own (the wall mirrors the particle's stress, a rough wall)", "deg", 0.0, 0.0, 89.99,
                             USPH_PROP_DERIVED | USPH_PROP_PER_PARTICLE),
};
inline constexpr auto friction_angle = usph::sdk::scalar_handle(properties, "friction_angle");
inline constexpr auto cohesion = usph::sdk::scalar_handle(properties, "cohesion");
inline constexpr auto rest_density = usph::sdk::scalar_handle(properties, "rest_density");
inline constexpr auto shear_modulus = usph::sdk::scalar_handle(properties, "shear_modulus");
inline constexpr auto wall_friction_angle = usph::sdk::scalar_handle(properties, "wall_friction_angle");

inline constexpr usph_channel_desc channels[] = {
    usph::sdk::channel("sand_stress", "deviatoric stress s (xx, yy, zz, xy, xz, yz), tension positive", "Pa",
                       USPH_CHANNEL_REAL, 6, USPH_CHANNEL_PERSISTENT),
    usph::sdk::channel("sand_velocity_gradient", "L = grad v at the step's end (3x3, row-major: dv_r/dx_c)", "1/s",
                       USPH_CHANNEL_REAL, 9, USPH_CHANNEL_NO_OUTPUT),
    usph::sdk::channel("sand_yield_pressure", "the pressure the yield cone uses: Shepard average of the sand "
                       "neighbors' pressures (clamped at 0), sum V p W / sum V W", "Pa", USPH_CHANNEL_REAL, 1,
                       USPH_CHANNEL_NO_OUTPUT),
    usph::sdk::channel("sand_yielding", "1 where the stress is on the yield cone (the sand flows), 0 inside it", "1",
                       USPH_CHANNEL_INT32, 1, 0u),
};
inline constexpr auto stress = usph::sdk::channel_handle<usph_real>(channels, "sand_stress");
inline constexpr auto velocity_gradient = usph::sdk::channel_handle<usph_real>(channels, "sand_velocity_gradient");
inline constexpr auto yield_pressure = usph::sdk::channel_handle<usph_real>(channels, "sand_yield_pressure");
inline constexpr auto yielding = usph::sdk::channel_handle<int32_t>(channels, "sand_yielding");

// Drucker-Prager constants for plane strain (Bui et al. 2008): alpha = tan phi / sqrt(9 + 12 tan^2 phi),
// k = 3 c / sqrt(9 + 12 tan^2 phi); the cone is sqrt(J2) <= 3 alpha p + k.
struct Cone {
  double alpha, k;
};
inline Cone cone(double phi_degrees, double c) {
  const double t = std::tan(phi_degrees * M_PI / 180.0), root = std::sqrt(9.0 + 12.0 * t * t);
  return {t / root, 3.0 * c / root};
}

void velocity_gradient_pass(const usph_pass_context& ctx);
void stress_force_pass(const usph_pass_context& ctx);
void stress_update_pass(const usph_pass_context& ctx);

}  // namespace usph_sand
