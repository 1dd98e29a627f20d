// fluid: what the plugin's files share (property and channel tables with their handles, the per-instance state,
// the pass kernels each file defines). See README.md for the equations, parameters and failure modes.
#pragma once

#include <cmath>
#include <vector>

#include <usph/sdk.hpp>
#include <usph/state.hpp>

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
                             "|g| along -y used to derive speed_of_sound, the hydrostatic start and the walls' hydrostatic "
                             "correction (Adami 2012); set it to the "
                             "scene's gravity",
                             "m/s^2", 9.81, 0.0, 1.0e4),
    usph::sdk::bool_property("hydrostatic_start",
                             "start each fluid set compressed to hydrostatic equilibrium along y (no initial "
                             "acoustic collapse; WCSPH only)",
                             true),
    usph::sdk::enum_property("pressure_solver",
                             "wcsph: weakly compressible, Tait equation of state (Becker & Teschner 2007); dfsph: "
                             "divergence-free SPH (Bender & Koschier 2017), incompressible to density_tolerance; "
                             "the same for every fluid instance of a scene",
                             "wcsph|dfsph", 0),
    usph::sdk::real_property("density_tolerance",
                             "DFSPH: the constant-density solve stops when the mean density error is below this "
                             "fraction of rho0; the step is bounded so the non-pressure accelerations compress by at "
                             "most 10 times this per step (|a| dt^2 / d)",
                             "1", 5.0e-4, 1.0e-9, 0.1),
    usph::sdk::real_property("divergence_tolerance",
                             "DFSPH: the divergence-free solve stops when the mean density change rate times dt is "
                             "below this fraction of rho0 (SPlisHSPlasH's 0.1 %)",
                             "1", 1.0e-3, 1.0e-9, 1.0),
    usph::sdk::int_property("max_iterations", "DFSPH: most iterations of each solve per step", 100.0, 1.0, 1.0e4),
    usph::sdk::bool_property("free_surface",
                             "DFSPH: true (a fluid with a free surface): the solves correct compression only, the "
                             "pressure is at least 0; false (a fluid that fills a periodic domain): they correct "
                             "rarefaction too, and the pressure may be negative (in a closed tank under gravity the "
                             "divergence-free solve diverged; fluid README)",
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
inline constexpr auto pressure_solver = usph::sdk::scalar_handle(properties, "pressure_solver");
inline constexpr auto density_tolerance = usph::sdk::scalar_handle(properties, "density_tolerance");
inline constexpr auto divergence_tolerance = usph::sdk::scalar_handle(properties, "divergence_tolerance");
inline constexpr auto max_iterations = usph::sdk::scalar_handle(properties, "max_iterations");
inline constexpr auto free_surface = usph::sdk::scalar_handle(properties, "free_surface");

inline constexpr usph_channel_desc channels[] = {
    usph::sdk::channel("fluid_volume",
                       "particle volume seen by the fluid: m/rho0 for moving particles, the Akinci boundary volume "
                       "1 / sum_k W_bk for boundary particles",
                       "m^3", USPH_CHANNEL_REAL, 1, USPH_CHANNEL_PERSISTENT),
    usph::sdk::channel("fluid_xsph_dv", "XSPH velocity correction of the step", "m/s", USPH_CHANNEL_REAL, 3,
                       USPH_CHANNEL_NO_OUTPUT | USPH_CHANNEL_ON_REQUEST),
    usph::sdk::channel("fluid_kappa",
                       "DFSPH warm start: the last step's kappa of the constant-density solve times dt^2 (component "
                       "0) and of the divergence-free solve times dt (component 1)",
                       "m^2", USPH_CHANNEL_REAL, 2,
                       USPH_CHANNEL_PERSISTENT | USPH_CHANNEL_NO_OUTPUT | USPH_CHANNEL_ON_REQUEST),
    usph::sdk::channel("fluid_reaction",
                       "DFSPH, on a solid particle (no fluid weight, not a static boundary): the pressure impulse "
                       "its solves gave the fluid beside it, with the opposite sign, that the particle has not yet "
                       "received as a force",
                       "kg m/s", USPH_CHANNEL_REAL, 3,
                       USPH_CHANNEL_PERSISTENT | USPH_CHANNEL_NO_OUTPUT | USPH_CHANNEL_ON_REQUEST),
};

inline constexpr auto volume = usph::sdk::channel_handle<usph_real>(channels, "fluid_volume");
inline constexpr auto xsph_dv = usph::sdk::channel_handle<usph_real>(channels, "fluid_xsph_dv");
inline constexpr auto kappa = usph::sdk::channel_handle<usph_real>(channels, "fluid_kappa");
inline constexpr auto reaction = usph::sdk::channel_handle<usph_real>(channels, "fluid_reaction");

// Neighbors per block of the blocked pair loops (wcsph.cpp, dfsph.cpp's factor pass).
inline constexpr int kBlock = 64;

// The force pass's j-side data that only the state stage derives, 32 bytes per particle of the store (issue 14,
// mark 4: it was 104, with copies of what the host holds). The force pass reads the rest where it lives, from the
// host's arrays (velocities, masses, volumes, weights) and the property views (nu, the boundary viscosity): a row's
// neighbors come in runs of a cell's contiguous particles, so those loads stream. Where the packed copy held a 0
// for a static boundary or a solid (its mass, weight or viscosity), every term that reads the host's value instead
// is multiplied by that neighbor's pair weight, which is 0, so the sums are the same to the bit.
struct PackedState {
  double pressure_term;  // m_j^2 p_j / rho_j^2 (Solenthaler & Pajarola's p_j / delta_j^2)
  double mirror;         // rho0_j p_j (1/rho_j^2 + 1/rho0_j^2): j's Akinci term against a boundary share
  double visc_volume;    // m_j / rho_j (fluid) or V_j (boundary, solid)
  double wall_pressure;  // p_b >= 0 of a static boundary particle (Adami et al. 2012, eq. 27); -1: none (mirror)
};

// n elements whose old contents are not needed (a per-step array rewritten whole). Growing frees the old array
// first and adds a sixteenth, where resize() would copy it into one of twice the size while still holding it: for
// the stored gradients (12 B per list entry in 3D) that was three times the array at the peak.
template <class T>
void resize_unkept(std::vector<T>& v, size_t n) {
  if (n > v.capacity()) {
    std::vector<T>().swap(v);
    v.reserve(n + n / 16);
  }
  v.resize(n);
}

// DFSPH's per-step arrays (allocated only when it runs) and its statistics.
struct Dfsph {
  enum Mode { divergence = 0, density = 1 } mode = density;
  std::vector<double> factor;     // alpha_i (Bender & Koschier 2017, eq. 11), in the SDK's volume form
  std::vector<double> source;     // divergence: max(D rho/Dt / rho0, 0); density: rho*/rho0 after the forces
  std::vector<double> kappa;      // the current solve's kappa (m^2/s^2); 0 on particles that do not take part
  std::vector<double> accel;      // pressure acceleration from kappa, 3 per particle (x, y, z); 0 likewise
  std::vector<double> rest;       // rho0_i on the particles that take part, 0 elsewhere (a boundary's may be NaN)
  std::vector<double> partner;    // what min(w_i, .) turns into the pair weight: w_j, or +inf for a boundary
  std::vector<double> role;       // set in the begin stage: +V_j (carries the fluid), -V_j (static boundary, solid)
  std::vector<double> error;      // per particle: the residual |min(s - A kappa, 0)| of the last iteration
  std::vector<uint8_t> deficient; // too few neighbors for the divergence solve (SPlisHSPlasH: 20 in 3D, 7 in 2D)
  // max(sum_j V_j (a_i - a_j) . grad W_ij, 0) for the non-pressure accelerations a: the compression they cause in a
  // step is this times dt^2 (1/s^2); a uniform acceleration (gravity) compresses only against walls
  std::vector<double> force_compression;
  // The constant-density solve's pressure impulse on each solid particle, 3 per particle: added to its pending
  // reaction (the fluid_reaction channel) once the step is accepted.
  std::vector<double> density_impulse;
  // Per list entry n (i's neighbor j): V_j grad W_ij at the begin stage's positions, without weights, 0 where j
  // takes no part (beyond the support, coincident, a neighbor without the fluid); component a at a * entries + n.
  // The factor pass in the density stage fills it; each solve iteration's pair loops then stream it (unit stride,
  // vectorized) instead of gathering j's position and evaluating sqrt and the kernel. The lists are fixed from the
  // begin stage to the end stage of a step (ABI contract, 4). Stored in float (relative error 6e-8, far below the
  // solves' tolerances; the sums are in double): 12 bytes per list entry in 3D, 8 in 2D.
  std::vector<float> pair_gradient;
  // With solids only: the positions at the begin stage (component a at a * particles + i), which the reaction pass
  // reads after the constant-density solve has moved the particles, so that it sums the stored gradients' pairs.
  std::vector<double> begin_position;
  size_t entries = 0;
  const float* gradient(int axis) const { return pair_gradient.data() + size_t(axis) * entries; }
  double dt = 0.0;                // the step the current solve works with
  bool weighted = false;          // the pressure acceleration with pair weights (when applied), or without
  bool two_sided = false;         // free_surface: false; rarefaction is corrected too (kappa of either sign)
  double target = 1.0;            // what the source is driven to: rho0 (1) or 0, or with two_sided its mean
  double max_force_compression = -1.0;  // its largest value in the last density solve; < 0 before the first
  double delivery_dt = 0.0;  // the step the forces stage divides the pending reactions by (the previous one)
  bool solids = false;       // this step has solid particles (set in the begin stage): the reaction passes run
  int64_t density_solves = 0, divergence_solves = 0, density_iterations = 0, divergence_iterations = 0;
  int max_density_iterations = 0, max_divergence_iterations = 0;
  bool warned_density = false, warned_divergence = false;
  void resize(size_t n);
};

struct Instance {
  double derived_c = 0.0;
  bool dfsph = false;  // pressure_solver: dfsph
  std::vector<PackedState> state;
  // alpha_j h c_j of the artificial viscosity (0 without Tait pressure): per particle only where alpha or c differ
  // between particles (blended instances); otherwise the force pass takes one value for all.
  std::vector<double> artificial;
  Dfsph solver;
  // Checkpoints (ABI 1.3): what setup derived and the solver's counters; the per-step buffers are rebuilt.
  void save(usph::sdk::StateWriter& w) const;
  void load(usph::sdk::StateReader& r);
};

inline Instance& instance(const usph_pass_context& c) { return *static_cast<Instance*>(c.instance); }
inline bool is_boundary(const usph_pass_context& c, int32_t i) { return c.set_is_boundary[c.set_index[i]] != 0; }
// A moving particle that carries no fluid (a rigid, elastic, cloth or sand particle): a moving boundary to the fluid.
inline bool is_solid(const usph_pass_context& c, int32_t i) {
  return usph::sdk::weight(c, i) == 0.0 && !is_boundary(c, i);
}
// Uniform zero is the common case: the XSPH sums are skipped, and the channel fluid_xsph_dv is not even allocated.
inline bool xsph_on(const usph_pass_context& c) {
  return !(usph::sdk::uniform(c, xsph) && usph::sdk::get(c, xsph, 0) == 0.0);
}
inline double sound_speed(const usph_pass_context& c, int32_t i) {
  const double given = usph::sdk::get(c, speed_of_sound, i);
  return std::isnan(given) ? instance(c).derived_c : given;
}

// alpha h c, as the force pass's artificial viscosity takes it (Becker & Teschner 2007, eq. 10).
inline double artificial_coefficient(const usph_pass_context& c, int32_t i) {
  return usph::sdk::get(c, artificial_viscosity, i) * 0.5 * c.support * sound_speed(c, i);
}

// One alpha h c for every particle (a uniform alpha and c): the force pass then needs no per-particle copy.
inline bool artificial_uniform(const usph_pass_context& c) {
  return usph::sdk::uniform(c, artificial_viscosity) && usph::sdk::uniform(c, speed_of_sound);
}

// The pair loops are compiled for AVX-512, AVX2 and baseline x86-64 and picked at load time (its 32 vector
// registers remove the force loop's register spills), so the plugin stays portable.
// Not under ThreadSanitizer: its runtime is not up when the clones' ifunc resolvers run at load, and they crash.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define USPH_FLUID_CLONES [[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
#else
#define USPH_FLUID_CLONES
#endif

// boundary.cpp: Akinci volumes (setup).
void boundary_volume(const usph_pass_context& c);
void wall_pressure(const usph_pass_context& c);
// wcsph.cpp: the WCSPH passes.
void pack(const usph_pass_context& c);
void density(const usph_pass_context& c);
void equation_of_state(const usph_pass_context& c);
void forces(const usph_pass_context& c);
void apply_xsph(const usph_pass_context& c);
// hydrostatic_start.cpp: setup of the initial compression.
void derive_sound_speed(const usph_pass_context& c);
void hydrostatic_start(const usph_pass_context& c);
// ABI 1.4: volumes and the derived speed of sound for emitted particles.
void fluid_particles_added(const usph_pass_context& c);
// dfsph.cpp: the divergence-free and constant-density solves and their passes.
void dfsph_factor(const usph_pass_context& c);
void dfsph_divergence_source(const usph_pass_context& c);
void dfsph_density_source(const usph_pass_context& c);
void dfsph_accel(const usph_pass_context& c);
void dfsph_divergence_update(const usph_pass_context& c);
void dfsph_density_update(const usph_pass_context& c);
void dfsph_apply_divergence(const usph_pass_context& c);
void dfsph_apply_density(const usph_pass_context& c);
void dfsph_reaction(const usph_pass_context& c);
void dfsph_deliver_reaction(const usph_pass_context& c);
void dfsph_commit_reaction(const usph_pass_context& c);
usph_status dfsph_divergence_solve(const usph_pass_context& c);
usph_status dfsph_density_solve(const usph_pass_context& c);

// The pass table (its order is the run_pass index, found by name with pass_index).
inline constexpr usph_pass_desc passes[] = {
    usph::sdk::pass("boundary_volume", USPH_PASS_PAIR, USPH_STAGE_SETUP, &usph::sdk::kernel<&boundary_volume>),
    usph::sdk::pass("pack", USPH_PASS_PARTICLE, USPH_STAGE_BEGIN, &usph::sdk::kernel<&pack>),
    usph::sdk::pass("density", USPH_PASS_PAIR, USPH_STAGE_DENSITY, &usph::sdk::kernel<&density>),
    usph::sdk::pass("dfsph_factor", USPH_PASS_PAIR, USPH_STAGE_DENSITY, &usph::sdk::kernel<&dfsph_factor>),
    usph::sdk::pass("equation_of_state", USPH_PASS_PARTICLE, USPH_STAGE_STATE, &usph::sdk::kernel<&equation_of_state>),
    usph::sdk::pass("pressure_viscosity", USPH_PASS_PAIR, USPH_STAGE_FORCES, &usph::sdk::kernel<&forces>),
    usph::sdk::pass("xsph", USPH_PASS_PARTICLE, USPH_STAGE_INTEGRATE, &usph::sdk::kernel<&apply_xsph>),
    usph::sdk::on_demand_pass("wall_pressure", USPH_PASS_PAIR, USPH_STAGE_FORCES, &usph::sdk::kernel<&wall_pressure>),
    usph::sdk::on_demand_pass("dfsph_divergence_source", USPH_PASS_PAIR, USPH_STAGE_STATE,
                              &usph::sdk::kernel<&dfsph_divergence_source>),
    usph::sdk::on_demand_pass("dfsph_accel", USPH_PASS_PAIR, USPH_STAGE_STATE, &usph::sdk::kernel<&dfsph_accel>),
    usph::sdk::on_demand_pass("dfsph_divergence_update", USPH_PASS_PAIR, USPH_STAGE_STATE,
                              &usph::sdk::kernel<&dfsph_divergence_update>),
    usph::sdk::on_demand_pass("dfsph_apply_divergence", USPH_PASS_PARTICLE, USPH_STAGE_STATE,
                              &usph::sdk::kernel<&dfsph_apply_divergence>),
    usph::sdk::on_demand_pass("dfsph_density_source", USPH_PASS_PAIR, USPH_STAGE_INTEGRATE,
                              &usph::sdk::kernel<&dfsph_density_source>),
    usph::sdk::on_demand_pass("dfsph_density_update", USPH_PASS_PAIR, USPH_STAGE_INTEGRATE,
                              &usph::sdk::kernel<&dfsph_density_update>),
    usph::sdk::on_demand_pass("dfsph_apply_density", USPH_PASS_PARTICLE, USPH_STAGE_INTEGRATE,
                              &usph::sdk::kernel<&dfsph_apply_density>),
    usph::sdk::on_demand_pass("dfsph_reaction", USPH_PASS_PAIR, USPH_STAGE_STATE, &usph::sdk::kernel<&dfsph_reaction>),
    usph::sdk::on_demand_pass("dfsph_deliver_reaction", USPH_PASS_PARTICLE, USPH_STAGE_FORCES,
                              &usph::sdk::kernel<&dfsph_deliver_reaction>),
    usph::sdk::on_demand_pass("dfsph_commit_reaction", USPH_PASS_PARTICLE, USPH_STAGE_END,
                              &usph::sdk::kernel<&dfsph_commit_reaction>),
};

}  // namespace usph_fluid
