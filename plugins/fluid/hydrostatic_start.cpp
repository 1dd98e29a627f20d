// fluid: setup of a fluid at rest. The speed of sound derived from the fluid's height (10 sqrt(2 g H), about 1 %
// density error; Monaghan 1994 / Becker & Teschner 2007, sec. 3) and the initial compression to hydrostatic
// equilibrium along y (linearised Tait equation), so that a column does not first collapse and ring.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fluid.hpp"

namespace usph_fluid {

void derive_sound_speed(const usph_pass_context& c) {
  Instance& in = instance(c);
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  for (int32_t i = 0; i < c.particle_count; ++i)
    if (usph::sdk::weight(c, i) > 0.0 && !is_boundary(c, i)) {
      lo = std::min(lo, c.position[1][i]);
      hi = std::max(hi, c.position[1][i]);
    }
  const double height = hi >= lo ? hi - lo + c.spacing : c.spacing;
  const double g = usph::sdk::get(c, reference_gravity, 0);
  in.derived_c = 10.0 * std::sqrt(2.0 * g * height);
  // Warn once when a given speed of sound makes the hydrostatic compression g H / c^2 exceed 3 %. A particle
  // without fluid weight at setup counts too: it may become fluid later (a melting solid) and then uses its own c.
  double c_min = std::numeric_limits<double>::max();
  bool any_given = false, any_derived = false;
  for (int32_t i = 0; i < c.particle_count; ++i) {
    if (is_boundary(c, i)) continue;
    const double given = usph::sdk::get(c, speed_of_sound, i);
    if (std::isnan(given)) {
      any_derived = true;
      continue;
    }
    any_given = true;
    if (usph::sdk::weight(c, i) > 0.0) c_min = std::min(c_min, given);
  }
  std::string msg;
  if (any_derived && hi < lo) {
    msg = "no particle carries this fluid at setup (it appears later, as a melting solid does), so the speed of sound "
          "derived from the fluid's height uses one particle spacing: c = " + std::to_string(in.derived_c) +
          " m/s; give speed_of_sound for a fluid that is not there at the start";
    usph::sdk::report(c, USPH_LOG_WARNING, msg.c_str());
  } else if (any_derived) {
    msg = "speed_of_sound derived: c = " + std::to_string(in.derived_c) + " m/s = 10 sqrt(2 g H) for fluid height H = " +
          std::to_string(height) + " m, g = " + std::to_string(g) + " m/s^2 (expected density error about " +
          std::to_string(100.0 * g * height / (in.derived_c * in.derived_c)) + " % at rest)";
    usph::sdk::report(c, USPH_LOG_INFO, msg.c_str());
  }
  if (any_given && c_min < std::numeric_limits<double>::max()) {
    const double err = g * height / (c_min * c_min);
    if (err > 0.03) {
      msg = "speed_of_sound " + std::to_string(c_min) + " m/s is low for a fluid " + std::to_string(height) +
            " m deep: expect about " + std::to_string(100.0 * err) + " % compression at rest (1 % needs c >= " +
            std::to_string(std::sqrt(g * height / 0.01)) + " m/s)";
      usph::sdk::report(c, USPH_LOG_WARNING, msg.c_str());
    }
  }
}

// Moves the fluid down to hydrostatic equilibrium along y. With layers of height d (all fluid particles that
// start hydrostatically), p(y) = g * integral_y^top rho0(s) ds, each layer compresses by p / (rho0 c^2)
// (linearised Tait), and a particle moves down by the compression of every layer below it. Without it the
// column first collapses and rings acoustically for seconds. Layered fluids of different density are handled;
// side-by-side columns of different height are treated as one.
void hydrostatic_start(const usph_pass_context& c) {
  auto starts = [&](int32_t i) {
    return usph::sdk::weight(c, i) > 0.0 && !is_boundary(c, i) && usph::sdk::get(c, hydrostatic, i) > 0.5;
  };
  double lo = 1e300, hi = -1e300;
  for (int32_t i = 0; i < c.particle_count; ++i)
    if (starts(i)) lo = std::min(lo, c.position[1][i]), hi = std::max(hi, c.position[1][i]);
  if (!(hi >= lo)) return;
  const double d = c.spacing, bottom = lo - 0.5 * d;
  const size_t layers = size_t(std::floor((hi - bottom) / d)) + 1;
  std::vector<double> rho_sum(layers, 0.0), c2_sum(layers, 0.0), g_sum(layers, 0.0);
  std::vector<int> count(layers, 0);
  for (int32_t i = 0; i < c.particle_count; ++i) {
    if (!starts(i)) continue;
    const size_t l = std::min(layers - 1, size_t((c.position[1][i] - bottom) / d));
    const double cs = sound_speed(c, i);
    rho_sum[l] += usph::sdk::get(c, rest_density, i);
    c2_sum[l] += cs * cs;
    g_sum[l] += usph::sdk::get(c, reference_gravity, i);
    ++count[l];
  }
  // Pressure at each layer's centre (from the top down), then the cumulative shift at each layer's bottom.
  std::vector<double> shift(layers + 1, 0.0), strain(layers, 0.0);
  double p_top = 0.0;
  for (size_t l = layers; l-- > 0;) {
    if (!count[l]) continue;
    const double rho = rho_sum[l] / count[l], g = g_sum[l] / count[l];
    const double p = p_top + 0.5 * rho * g * d;
    strain[l] = p / (rho * c2_sum[l] / count[l]);
    p_top += rho * g * d;
  }
  for (size_t l = 0; l < layers; ++l) shift[l + 1] = shift[l] + strain[l] * d;
  for (int32_t i = 0; i < c.particle_count; ++i) {
    if (!starts(i)) continue;
    const double u = (c.position[1][i] - bottom) / d;
    const size_t l = std::min(layers - 1, size_t(u));
    c.position[1][i] -= shift[l] + (u - double(l)) * strain[l] * d;
  }
}

}  // namespace usph_fluid

namespace usph_fluid {

// ABI 1.4: emitted particles get the volume the setup pass gives a fluid particle, and a derived speed of sound
// that covers their fall: c >= 10 sqrt(2 g H + v^2), H from the highest fluid particle to the lowest boundary
// particle (a floor; without boundaries the lowest particle), v the fastest new particle (an emitter into an empty set has no height at setup). Raising c
// mid-run raises the pressure of fluid compressed under the old one: a small jolt, once.
void fluid_particles_added(const usph_pass_context& c) {
  double* v = usph::sdk::data(c, volume);
  double top = -std::numeric_limits<double>::max(), bottom = std::numeric_limits<double>::max(), vmax2 = 0.0;
  for (int32_t i = c.begin; i < c.end; ++i) {
    const double rho0 = std::isfinite(c.rest_density[i]) ? c.rest_density[i] : 0.0;
    const double lattice = c.dimensions == 3 ? c.spacing * c.spacing * c.spacing : c.spacing * c.spacing;
    v[i] = rho0 > 0.0 ? c.mass[i] / rho0 : lattice;
    double v2 = 0.0;
    for (uint32_t a = 0; a < c.dimensions; ++a) v2 += c.velocity[a][i] * c.velocity[a][i];
    if (usph::sdk::weight(c, i) > 0.0) vmax2 = std::max(vmax2, v2);
  }
  // The floor: the lowest boundary particle (fluid that fell off the scene does not count), else the lowest particle.
  double lowest = bottom;
  for (int32_t i = 0; i < c.particle_count; ++i) {
    lowest = std::min(lowest, c.position[1][i]);
    if (is_boundary(c, i)) bottom = std::min(bottom, c.position[1][i]);
    if (usph::sdk::weight(c, i) > 0.0 && !is_boundary(c, i)) top = std::max(top, c.position[1][i]);
  }
  if (bottom == std::numeric_limits<double>::max()) bottom = lowest;
  Instance& in = instance(c);
  if (in.dfsph || !(top >= bottom)) return;
  const double g = usph::sdk::get(c, reference_gravity, 0);
  const double needed = 10.0 * std::sqrt(2.0 * g * (top - bottom + c.spacing) + vmax2);
  // Only a rise of more than 5 %: each emission raises the fluid's top a little, and every change of c is a jump
  // in the pressure of the fluid already there.
  if (needed <= 1.05 * in.derived_c) return;
  in.derived_c = needed;
  const std::string msg = "speed_of_sound derived anew for emitted fluid: c = " + std::to_string(needed) +
                          " m/s = 10 sqrt(2 g H + v^2), H = " + std::to_string(top - bottom + c.spacing) +
                          " m from the highest fluid particle to the floor, v = " + std::to_string(std::sqrt(vmax2)) + " m/s";
  usph::sdk::report(c, USPH_LOG_INFO, msg.c_str());
}

}  // namespace usph_fluid
