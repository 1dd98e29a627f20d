// fluid: what the plugin's files share (property and channel tables with their handles, the per-instance state,
// the pass kernels each file defines). See README.md for the equations, parameters and failure modes.
#pragma once

#include <cmath>
#include <vector>

#include <usph/sdk.hpp>

namespace usph_fluid {

inline constexpr usph_property_desc properties[] = {
    usph::sdk::real_property("rest_density", "rest density rho0 of the fluid (kg/m^3 in 2D too: the mass is rho0 d^2 "
                             "per metre of depth)", "kg/m^3", 1000.0, 1.0, 1.0e5,
                             USPH_PROP_ANIMATABLE | USPH_PROP_PER_PARTICLE),
    usph::sdk::real_property("viscosity", "kinematic viscosity nu (Morris 1997 laminar term); water is 1e-6",
                             "m^2/s", 1.0e-6, 0.0, 1.0e3, USPH_PROP_ANIMATABLE | USPH_PROP_PER_PARTICLE),
    usph::sdk::real_property("speed_of_sound",
                             "numerical speed of sound c of the Tait equation; absent: 10 sqrt(2 g H) from the "
                             "fluid's initial height H (g = 9.81), for about 1 % density error",
                             "m/s", 0.0, 0.01, 1.0e5, USPH_PROP_DERIVED | USPH_PROP_PER_PARTICLE),
    usph::sdk::real_property("xsph", "XSPH velocity smoothing factor epsilon (Monaghan 1989); 0 disables", "1",
                             0.0, 0.0, 1.0, USPH_PROP_ANIMATABLE | USPH_PROP_PER_PARTICLE),
    usph::sdk::real_property("boundary_viscosity",
                             "kinematic viscosity against boundary particles (wall friction); 0 is free slip",
                             "m^2/s", 0.0, 0.0, 1.0e3, USPH_PROP_ANIMATABLE | USPH_PROP_PER_PARTICLE),
    usph::sdk::real_property("gamma", "Tait exponent: p = rho0 c^2 / gamma ((rho/rho0)^gamma - 1)", "1", 7.0, 1.0,
                             7.0, USPH_PROP_PER_PARTICLE),
    usph::sdk::real_property("artificial_viscosity",
                             "alpha of the artificial viscosity of Becker & Teschner 2007 (eq. 10, after Monaghan "
                             "1992), acting on approaching pairs only; damps the acoustic noise of WCSPH",
                             "1", 0.1, 0.0, 1.0, USPH_PROP_ANIMATABLE | USPH_PROP_PER_PARTICLE),
    usph::sdk::real_property("reference_gravity",
                             "|g| along -y used to derive speed_of_sound and the hydrostatic start; set it to the "
                             "scene's gravity",
                             "m/s^2", 9.81, 0.0, 1.0e4),
    usph::sdk::bool_property("hydrostatic_start",
                             "start each fluid set compressed to hydrostatic equilibrium along y (no initial "
                             "acoustic collapse)",
                             true),
};

inline constexpr auto rest_density = usph::sdk::scalar_handle(properties, "rest_density");
inline constexpr auto viscosity = usph::sdk::scalar_handle(properties, "viscosity");
inline constexpr auto speed_of_sound = usph::sdk::scalar_handle(properties, "speed_of_sound");
inline constexpr auto xsph = usph::sdk::scalar_handle(properties, "xsph");
inline constexpr auto boundary_viscosity = usph::sdk::scalar_handle(properties, "boundary_viscosity");
inline constexpr auto tait_gamma = usph::sdk::scalar_handle(properties, "gamma");
inline constexpr auto artificial_viscosity = usph::sdk::scalar_handle(properties, "artificial_viscosity");
inline constexpr auto reference_gravity = usph::sdk::scalar_handle(properties, "reference_gravity");
inline constexpr auto hydrostatic = usph::sdk::scalar_handle(properties, "hydrostatic_start");

inline constexpr usph_channel_desc channels[] = {
    usph::sdk::channel("fluid_volume",
                       "particle volume seen by the fluid: m/rho0 for moving particles, the Akinci boundary volume "
                       "1 / sum_k W_bk for boundary particles",
                       "m^3", USPH_CHANNEL_REAL, 1, USPH_CHANNEL_PERSISTENT),
    usph::sdk::channel("fluid_xsph_dv", "XSPH velocity correction of the step", "m/s", USPH_CHANNEL_REAL, 3,
                       USPH_CHANNEL_NO_OUTPUT),
};

inline constexpr auto volume = usph::sdk::channel_handle<usph_real>(channels, "fluid_volume");
inline constexpr auto xsph_dv = usph::sdk::channel_handle<usph_real>(channels, "fluid_xsph_dv");

// Per-neighbor data gathered in the pair loops, packed so one neighbor is one or two cache lines.
struct Packed {
  double x, y, z, volume;
};
struct PackedState {
  double vx, vy, vz;
  double pressure_term;  // m_j^2 p_j / rho_j^2 (Solenthaler & Pajarola's p_j / delta_j^2)
  double is_boundary;    // 1 for static boundary particles, else 0
  double boundary_volume;
  double visc_volume;  // m_j / rho_j (moving) or V_b (boundary)
  double visc_nu;      // nu_j; 0 for boundary (the fluid particle's boundary_viscosity applies)
  double mass;         // m_j (moving), 0 (boundary)
  double av;           // alpha_j h c_j; 0 where the weight is 0
  double weight;       // w_j of the fluid (0 for boundaries)
};

struct Instance {
  double derived_c = 0.0;
  std::vector<Packed> packed;
  std::vector<PackedState> state;
};

inline Instance& instance(const usph_pass_context& c) { return *static_cast<Instance*>(c.instance); }
inline bool is_boundary(const usph_pass_context& c, int32_t i) { return c.set_is_boundary[c.set_index[i]] != 0; }
inline double sound_speed(const usph_pass_context& c, int32_t i) {
  const double given = usph::sdk::get(c, speed_of_sound, i);
  return std::isnan(given) ? instance(c).derived_c : given;
}

// The pair loops are compiled for AVX-512, AVX2 and baseline x86-64 and picked at load time (its 32 vector
// registers remove the force loop's register spills), so the plugin stays portable.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define USPH_FLUID_CLONES [[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
#else
#define USPH_FLUID_CLONES
#endif

// boundary.cpp: Akinci volumes (setup).
void boundary_volume(const usph_pass_context& c);
// wcsph.cpp: the WCSPH passes.
void pack(const usph_pass_context& c);
void density(const usph_pass_context& c);
void equation_of_state(const usph_pass_context& c);
void forces(const usph_pass_context& c);
void apply_xsph(const usph_pass_context& c);
// hydrostatic_start.cpp: setup of the initial compression.
void derive_sound_speed(const usph_pass_context& c);
void hydrostatic_start(const usph_pass_context& c);

}  // namespace usph_fluid
