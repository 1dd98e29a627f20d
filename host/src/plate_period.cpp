#include "plate_period.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace usph::host {

namespace {
double property_of(const BehaviorSpec& b, const char* name) {
  const usph_behavior_desc& d = b.loaded->desc;
  for (uint32_t k = 0; k < d.property_count; ++k)
    if (std::strcmp(d.properties[k].name, name) == 0) return b.values[k][0];
  return std::nan("");
}

int32_t index_of_id(const core::Simulation& sim, int64_t id) {
  const auto& ps = sim.particles();
  for (int32_t i = 0; i < ps.size(); ++i)
    if (ps.ids()[i] == id) return i;
  return -1;
}
}  // namespace

double plate_theory_period(const SceneSpec& scene, double length, double thickness) {
  for (const BehaviorSpec& b : scene.behaviors) {
    if (!b.loaded || std::strcmp(b.loaded->desc.id, "elastic") != 0) continue;
    const double E = property_of(b, "youngs_modulus"), nu = property_of(b, "poisson_ratio");
    const double rho = property_of(b, "rest_density"), k = 1.875 / length;
    const double omega = std::sqrt(E / (1.0 - nu * nu) * thickness * thickness * std::pow(k, 4) / (12.0 * rho));
    return 2.0 * M_PI / omega;
  }
  return std::nan("");
}

double oscillation_period(core::Simulation& sim, const std::array<double, 3>& probe, int axis, double end) {
  const auto& ps = sim.particles();
  int64_t id = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int32_t i = 0; i < ps.size(); ++i) {
    const double d = std::hypot(ps.x(0)[i] - probe[0], ps.x(1)[i] - probe[1], ps.x(2)[i] - probe[2]);
    if (d < best) best = d, id = ps.ids()[i];
  }
  const double rest = ps.x(axis)[index_of_id(sim, id)];
  std::vector<double> crossings;
  double t0 = sim.time(), y0 = 0.0;
  constexpr int samples = 2000;
  for (int k = 1; k <= samples; ++k) {
    sim.advance_to(end * k / samples);
    const double y = ps.x(axis)[index_of_id(sim, id)] - rest;
    if (k > 1 && y0 < 0.0 && y >= 0.0) crossings.push_back(t0 + (sim.time() - t0) * y0 / (y0 - y));
    t0 = sim.time(), y0 = y;
  }
  if (crossings.size() < 2) return std::nan("");
  return (crossings.back() - crossings.front()) / double(crossings.size() - 1);
}

}  // namespace usph::host
