// fluid: weakly compressible SPH (WCSPH) after Becker & Teschner 2007, with boundary particles after Akinci et al.
// 2012 and the number-density formulation of Solenthaler & Pajarola 2008 (so fluids of different rest density
// share a tank). See README.md for the equations, parameters and failure modes. This file holds the descriptor,
// the stage hooks and the step limit; wcsph.cpp the passes, boundary.cpp the Akinci volumes,
// hydrostatic_start.cpp the setup of a fluid at rest.
#include <algorithm>
#include <cmath>
#include <new>

#include "fluid.hpp"

namespace usph_fluid {
namespace {

usph_status on_stage(const usph_pass_context& c, uint32_t stage) {
  Instance& in = instance(c);
  if (stage == USPH_STAGE_SETUP) {
    derive_sound_speed(c);
    hydrostatic_start(c);
    return USPH_OK;
  }
  in.packed.resize(size_t(c.particle_count));
  in.state.resize(size_t(c.particle_count));
  return USPH_OK;
}

// Acoustic limit dt <= cfl h / (c + |v|max) and viscous limit dt <= 0.125 h^2 / nu (refdata/README.md).
double max_dt(const usph_pass_context& c) {
  const double h = 0.5 * c.support;
  double vmax2 = 0.0, cmax = 0.0, numax = 0.0;
  for (int32_t i = 0; i < c.particle_count; ++i) {
    if (usph::sdk::weight(c, i) == 0.0 || is_boundary(c, i)) continue;
    double v2 = 0.0;
    for (uint32_t a = 0; a < c.dimensions; ++a) v2 += c.velocity[a][i] * c.velocity[a][i];
    vmax2 = std::max(vmax2, v2);
    cmax = std::max(cmax, sound_speed(c, i));
    numax = std::max(numax, std::max(usph::sdk::get(c, viscosity, i),
                                     usph::sdk::get(c, boundary_viscosity, i)));
  }
  double dt = c.courant * h / (cmax + std::sqrt(vmax2));
  if (numax > 0.0) dt = std::min(dt, 0.125 * h * h / numax);
  return dt;
}

usph_status create(const usph_instance_info*, void** out) {
  try {
    *out = new Instance();
    return USPH_OK;
  } catch (...) {
    return USPH_OUT_OF_MEMORY;
  }
}
void destroy(void* p) { delete static_cast<Instance*>(p); }

constexpr usph_pass_desc passes[] = {
    usph::sdk::pass("boundary_volume", USPH_PASS_PAIR, USPH_STAGE_SETUP, &usph::sdk::kernel<&boundary_volume>),
    usph::sdk::pass("pack", USPH_PASS_PARTICLE, USPH_STAGE_BEGIN, &usph::sdk::kernel<&pack>),
    usph::sdk::pass("density", USPH_PASS_PAIR, USPH_STAGE_DENSITY, &usph::sdk::kernel<&density>),
    usph::sdk::pass("equation_of_state", USPH_PASS_PARTICLE, USPH_STAGE_STATE, &usph::sdk::kernel<&equation_of_state>),
    usph::sdk::pass("pressure_viscosity", USPH_PASS_PAIR, USPH_STAGE_FORCES, &usph::sdk::kernel<&forces>),
    usph::sdk::pass("xsph", USPH_PASS_PARTICLE, USPH_STAGE_INTEGRATE, &usph::sdk::kernel<&apply_xsph>),
};

usph_behavior_desc make_fluid() {
  usph_behavior_desc d = usph::sdk::behavior(
      "fluid", "1.1.0",
      "Weakly compressible SPH (Becker & Teschner 2007): density by summation in number-density form "
      "(Solenthaler & Pajarola 2008), Tait equation of state clamped at zero, symmetric pressure force, Morris et "
      "al. 1997 laminar viscosity, optional XSPH (Monaghan 1989); boundary particles after Akinci et al. 2012. "
      "Fluid pair terms carry the pair weight min(w_i, w_j), boundary terms w_i. "
      "Fails when c is too low for the flow (density error (v/c)^2 grows), and at very low viscosity without XSPH "
      "(particle noise).",
      properties, channels, passes);
  d.hook_stages = (1u << USPH_STAGE_SETUP) | (1u << USPH_STAGE_BEGIN);
  d.stage_hook = &usph::sdk::hook<&on_stage>;
  d.max_dt = &usph::sdk::max_dt<&max_dt>;
  d.create = &create;
  d.destroy = &destroy;
  return d;
}

const usph_behavior_desc fluid = make_fluid();
const usph_behavior_desc* const behaviors[] = {&fluid};
const usph_library_desc library = usph::sdk::library("usph-fluid", "1.1.0", behaviors);

}  // namespace
}  // namespace usph_fluid

const usph_library_desc* usph_fluid_entry(uint32_t, uint32_t, const usph_host_api*) { return &usph_fluid::library; }
USPH_PLUGIN_ENTRY(usph_fluid_entry)
USPH_ADVERTISE_BEHAVIOR(usph_fluid_entry, fluid)
