// fluid: weakly compressible SPH (WCSPH) after Becker & Teschner 2007, with boundary particles after Akinci et al.
// 2012 and the number-density formulation of Solenthaler & Pajarola 2008 (so fluids of different rest density
// share a tank), or divergence-free SPH after Bender & Koschier 2015/2017 (pressure_solver: dfsph). See README.md
// for the equations, parameters and failure modes. This file holds the descriptor, the stage hooks and the step
// limit; wcsph.cpp the WCSPH passes and the viscous forces both solvers share, dfsph.cpp the DFSPH solves,
// boundary.cpp the Akinci volumes, hydrostatic_start.cpp the setup of a fluid at rest.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <new>

#include "fluid.hpp"

namespace usph_fluid {
namespace {

constexpr uint32_t pass_deliver_reaction = usph::sdk::pass_index(passes, "dfsph_deliver_reaction");
constexpr uint32_t pass_commit_reaction = usph::sdk::pass_index(passes, "dfsph_commit_reaction");

// The solver is one per scene: blended instances could not average an enum.
usph_status choose_solver(const usph_pass_context& c) {
  if (!usph::sdk::uniform(c, pressure_solver)) {
    usph::sdk::report(c, USPH_LOG_ERROR,
                      "pressure_solver differs between the fluid instances of this scene; give every fluid the same "
                      "pressure_solver (wcsph or dfsph)");
    return USPH_INVALID_ARGUMENT;
  }
  instance(c).dfsph = usph::sdk::get(c, pressure_solver, 0) == 1.0;
  // What channel_requests asked for must be there (a host that allocates nothing it was asked for is broken).
  const bool missing = (instance(c).dfsph && !(usph::sdk::allocated(c, kappa) && usph::sdk::allocated(c, reaction))) ||
                       (xsph_on(c) && !usph::sdk::allocated(c, xsph_dv));
  if (missing) {
    usph::sdk::report(c, USPH_LOG_ERROR, "the host did not allocate the channels this fluid asked for");
    return USPH_ERROR;
  }
  return USPH_OK;
}

// ABI 1.7: the XSPH correction (24 B a particle) exists only where XSPH can be on (the passes' xsph_on), DFSPH's
// warm start and pending reactions (40 B) only in a scene that runs DFSPH.
uint64_t channel_requests(const usph_instance_info& info) {
  uint64_t bits = 0;
  if (usph::sdk::varies(info, xsph) || usph::sdk::get(info, xsph) != 0.0) bits |= usph::sdk::request_bit(xsph_dv);
  if (usph::sdk::get(info, pressure_solver) == 1.0)
    bits |= usph::sdk::request_bit(kappa) | usph::sdk::request_bit(reaction);
  return bits;
}

// A domain periodic on every axis has no free surface. The one-sided solves then aim at rho0 and cannot remove
// the lattice's uniform density excess (a uniform kappa pushes nowhere): in the conformance shear box the
// constant-density solve averaged 50 of its 100 iterations a step.
void warn_if_fully_periodic_with_free_surface(const usph_pass_context& c) {
  if (usph::sdk::get(c, free_surface, 0) == 0.0) return;
  for (uint32_t a = 0; a < c.dimensions; ++a)
    if (!(c.period[a] > 0.0)) return;
  usph::sdk::report(c, USPH_LOG_WARNING,
                    "DFSPH with free_surface: true in a domain periodic on every axis, which has no free surface: "
                    "the solves correct compression only and aim at the rest density, which a fluid that fills its "
                    "domain cannot reach; set free_surface: false");
}

usph_status on_stage(const usph_pass_context& c, uint32_t stage) {
  Instance& in = instance(c);
  switch (stage) {
    case USPH_STAGE_SETUP:
      if (const usph_status st = choose_solver(c); st != USPH_OK) return st;
      if (in.dfsph) warn_if_fully_periodic_with_free_surface(c);
      // An incompressible fluid starts at rest density: no speed of sound, no initial compression.
      if (!in.dfsph) {
        derive_sound_speed(c);
        hydrostatic_start(c);
      }
      return USPH_OK;
    case USPH_STAGE_BEGIN:
      in.state.resize(size_t(c.particle_count));
      in.artificial.resize(in.dfsph || artificial_uniform(c) ? 0 : size_t(c.particle_count));
      if (in.dfsph) {
        in.solver.resize(size_t(c.particle_count));
        // The factor pass stores a gradient per list entry (fluid.hpp): the host builds the lists before this
        // stage whenever a behavior has pair passes, as this one does.
        if (!c.neighbor_offsets) {
          usph::sdk::report(c, USPH_LOG_ERROR, "DFSPH found no neighbor lists at the begin stage (a host bug)");
          return USPH_INVALID_ARGUMENT;
        }
        in.solver.entries = size_t(c.neighbor_offsets[c.particle_count]);
        resize_unkept(in.solver.pair_gradient, in.solver.entries * c.dimensions);
        in.solver.solids = false;
        for (int32_t i = 0; i < c.particle_count && !in.solver.solids; ++i) in.solver.solids = is_solid(c, i);
        in.solver.begin_position.resize(in.solver.solids ? 3 * size_t(c.particle_count) : 0);
      }
      in.solver.two_sided = usph::sdk::get(c, free_surface, 0) == 0.0;
      return USPH_OK;
    case USPH_STAGE_STATE:
      if (!in.dfsph) return USPH_OK;
      in.solver.delivery_dt = c.dt;  // the previous step's, until the host chooses this one
      return dfsph_divergence_solve(c);
    case USPH_STAGE_FORCES: {
      if (in.dfsph && in.solver.solids)
        if (const usph_status st = c.host->run_pass(c.host_context, pass_deliver_reaction); st != USPH_OK) return st;
      // Walls (boundary sets) have lists (boundary_lists below) and take their pressure from the fluid beside them;
      // DFSPH mirrors its pressure at walls inside its solves (dfsph.cpp).
      bool walls = false;
      for (int32_t s = 0; s < c.set_count; ++s) walls = walls || c.set_is_boundary[s] != 0;
      if (!walls || in.dfsph) return USPH_OK;
      return c.host->run_pass(c.host_context, usph::sdk::pass_index(passes, "wall_pressure"));
    }
    case USPH_STAGE_INTEGRATE: return in.dfsph ? dfsph_density_solve(c) : USPH_OK;
    case USPH_STAGE_END:
      if (!in.dfsph || !in.solver.solids) return USPH_OK;
      return c.host->run_pass(c.host_context, pass_commit_reaction);
  }
  return USPH_OK;
}

// The DFSPH iteration counts for the run's summary line.
usph_status summary(void* p, char* buf, uint32_t size) {
  const Instance& in = *static_cast<const Instance*>(p);
  if (!in.dfsph || size == 0) return USPH_OK;
  const Dfsph& s = in.solver;
  auto mean = [](int64_t sum, int64_t n) { return n ? double(sum) / double(n) : 0.0; };
  std::snprintf(buf, size,
                "dfsph iterations per step: constant density mean %.2f (max %d), divergence-free mean %.2f (max %d)",
                mean(s.density_iterations, s.density_solves), s.max_density_iterations,
                mean(s.divergence_iterations, s.divergence_solves), s.max_divergence_iterations);
  return USPH_OK;
}

// DFSPH: the non-pressure accelerations compress the fluid in a step by dt^2 sum_j V_j (a_i - a_j) . grad W_ij
// (Dfsph::force_compression), which the constant-density solve must remove; beyond a few times its tolerance its
// Jacobi iteration, which builds a deep column's pressure slowly, leaves the bottom compressed and the column erupts
// (a 0.5 m column at rest with water's viscosity, d = 2 cm: 48 J of kinetic energy after 0.1 s at dt = 0.01 s).
// So the last density solve's largest is kept at most 7 x density_tolerance. Gravity compresses only against a
// wall: at rest the largest is the floor layer's, about 0.7 g / d, so this is the step the first step's bound,
// |a| dt^2 / d at most 10 x the tolerance (|a| the largest non-pressure acceleration, amax2 its square, at least
// reference_gravity), gives there; a shear or a fall far from the walls is not held back by it.
double dfsph_compression_dt(const usph_pass_context& c, double amax2) {
  const double tolerance = usph::sdk::get(c, density_tolerance, 0);
  const double rate = instance(c).solver.max_force_compression;
  if (rate >= 0.0) return rate > 0.0 ? std::sqrt(7.0 * tolerance / rate) : std::numeric_limits<double>::infinity();
  const double accel = std::max(std::sqrt(amax2), usph::sdk::get(c, reference_gravity, 0));
  if (!(accel > 0.0)) return std::numeric_limits<double>::infinity();
  return std::sqrt(10.0 * tolerance * c.spacing / accel);
}

// Acoustic limit dt <= cfl h / (c + |v|max) and viscous limit dt <= 0.125 h^2 / nu (refdata/README.md).
double max_dt(const usph_pass_context& c) {
  const double h = 0.5 * c.support;
  double vmax2 = 0.0, amax2 = 0.0, cmax = 0.0, numax = 0.0;
  for (int32_t i = 0; i < c.particle_count; ++i) {
    if (usph::sdk::weight(c, i) == 0.0 || is_boundary(c, i)) continue;
    double v2 = 0.0, a2 = 0.0;
    for (uint32_t a = 0; a < c.dimensions; ++a) {
      v2 += c.velocity[a][i] * c.velocity[a][i];
      a2 += c.acceleration[a][i] * c.acceleration[a][i];
    }
    vmax2 = std::max(vmax2, v2);
    if (std::isfinite(a2)) amax2 = std::max(amax2, a2);
    cmax = std::max(cmax, sound_speed(c, i));
    numax = std::max(numax, std::max(usph::sdk::get(c, viscosity, i),
                                     usph::sdk::get(c, boundary_viscosity, i)));
  }
  // DFSPH has no acoustic limit: the host's CFL bound on the velocity limits its step, and the compression bound.
  double dt = instance(c).dfsph ? dfsph_compression_dt(c, amax2) : c.courant * h / (cmax + std::sqrt(vmax2));
  if (numax > 0.0) dt = std::min(dt, 0.125 * h * h / numax);
  return dt;
}

usph_behavior_desc make_fluid() {
  usph_behavior_desc d = usph::sdk::behavior(
      "fluid", "1.5.1",
      "Weakly compressible SPH (Becker & Teschner 2007) or, with pressure_solver: dfsph, divergence-free SPH "
      "(Bender & Koschier 2015, 2017): density by summation in number-density form "
      "(Solenthaler & Pajarola 2008), Tait equation of state clamped at zero, symmetric pressure force, Morris et "
      "al. 1997 laminar viscosity, optional XSPH (Monaghan 1989); boundary particles after Akinci et al. 2012, "
      "static walls at their own pressure (Adami, Hu & Adams 2012, eq. 27). "
      "Fluid pair terms carry the pair weight min(w_i, w_j), boundary terms w_i; a solid particle (no fluid weight) "
      "is a moving boundary that takes the opposite force (under DFSPH a step late, README 'Solids under DFSPH'). "
      "Fails when c is too low for the flow (density error (v/c)^2 grows), and at very low viscosity without XSPH "
      "(particle noise).",
      properties, channels, passes);
  d.hook_stages = (1u << USPH_STAGE_SETUP) | (1u << USPH_STAGE_BEGIN) | (1u << USPH_STAGE_STATE) |
                  (1u << USPH_STAGE_FORCES) | (1u << USPH_STAGE_INTEGRATE) | (1u << USPH_STAGE_END);
  d.stage_hook = &usph::sdk::hook<&on_stage>;
  d.max_dt = &usph::sdk::max_dt<&max_dt>;
  d.boundary_lists = 1;
  d.channel_requests = &usph::sdk::channel_requests<&channel_requests>;
  d.create = &usph::sdk::create_state<Instance>;
  d.destroy = &usph::sdk::destroy_state<Instance>;
  d.summary = &summary;
  d.save_state = &usph::sdk::save_state<Instance>;
  d.load_state = &usph::sdk::load_state<Instance>;
  d.particles_added = &usph::sdk::kernel<&fluid_particles_added>;
  return d;
}

const usph_behavior_desc fluid = make_fluid();
const usph_behavior_desc* const behaviors[] = {&fluid};
const usph_library_desc library = usph::sdk::library("usph-fluid", "1.1.0", behaviors);

}  // namespace

void Instance::save(usph::sdk::StateWriter& w) const {
  w.put(derived_c);
  w.put(uint8_t(dfsph));
  const Dfsph& s = solver;
  for (int64_t v : {s.density_solves, s.divergence_solves, s.density_iterations, s.divergence_iterations}) w.put(v);
  w.put(int32_t(s.max_density_iterations));
  w.put(int32_t(s.max_divergence_iterations));
  w.put(uint8_t(s.warned_density));
  w.put(uint8_t(s.warned_divergence));
  w.put(s.max_force_compression);
}

void Instance::load(usph::sdk::StateReader& r) {
  derived_c = r.get<double>("the derived speed of sound");
  dfsph = r.get<uint8_t>("the solver flag") != 0;
  Dfsph& s = solver;
  for (int64_t* v : {&s.density_solves, &s.divergence_solves, &s.density_iterations, &s.divergence_iterations})
    *v = r.get<int64_t>("a DFSPH counter");
  s.max_density_iterations = r.get<int32_t>("a DFSPH counter");
  s.max_divergence_iterations = r.get<int32_t>("a DFSPH counter");
  s.warned_density = r.get<uint8_t>("a DFSPH flag") != 0;
  s.warned_divergence = r.get<uint8_t>("a DFSPH flag") != 0;
  s.max_force_compression = r.get<double>("the DFSPH step bound's compression");
}

}  // namespace usph_fluid

const usph_library_desc* usph_fluid_entry(uint32_t, uint32_t, const usph_host_api*) { return &usph_fluid::library; }
USPH_PLUGIN_ENTRY(usph_fluid_entry)
USPH_ADVERTISE_BEHAVIOR(usph_fluid_entry, fluid)
