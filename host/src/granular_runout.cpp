#include "granular_runout.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace usph::host {

double granular_runout(core::Simulation& sim, const std::string& set, double column_width, double end) {
  int index = -1;
  for (size_t s = 0; s < sim.sets().size(); ++s)
    if (sim.sets()[s].name == set) index = int(s);
  if (index < 0) return std::nan("");
  sim.advance_to(end);
  const auto& ps = sim.particles();
  std::vector<double> xs;
  for (int32_t i = 0; i < ps.size(); ++i)
    if (ps.sets()[i] == index) xs.push_back(ps.x(0)[i]);
  if (xs.empty()) return std::nan("");
  std::sort(xs.begin(), xs.end());
  // The front less stray grains: the 99th percentile, plus half a spacing (the particle's own extent).
  const double front = xs[size_t(0.99 * double(xs.size() - 1))] + 0.5 * sim.settings().spacing;
  return (front - column_width) / column_width;
}

}  // namespace usph::host
