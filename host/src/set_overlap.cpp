#include "set_overlap.hpp"

#include <cmath>

namespace usph::host {

bool OccupiedSpace::occupied(const std::array<double, 3>& p) const {
  // Closer than a spacing (less a hair: adjacent boxes on one lattice are exactly d apart) is too close for a fluid.
  const double limit2 = 0.998 * cell_ * cell_;
  const int64_t c[3] = {int64_t(std::floor(p[0] / cell_)), int64_t(std::floor(p[1] / cell_)),
                        int64_t(std::floor(p[2] / cell_))};
  for (int64_t i = c[0] - 1; i <= c[0] + 1; ++i)
    for (int64_t j = c[1] - 1; j <= c[1] + 1; ++j)
      for (int64_t k = c[2] - 1; k <= c[2] + 1; ++k) {
        const auto it = cells_.find(key(i, j, k));
        if (it == cells_.end()) continue;
        for (const auto& q : it->second) {
          const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
          if (dx * dx + dy * dy + dz * dz < limit2) return true;
        }
      }
  return false;
}

std::vector<std::array<double, 3>> OccupiedSpace::keep_free(const std::vector<std::array<double, 3>>& points) {
  std::vector<std::array<double, 3>> kept;
  kept.reserve(points.size());
  for (const auto& p : points)
    if (!occupied(p)) kept.push_back(p);
  for (const auto& p : kept)
    cells_[key(int64_t(std::floor(p[0] / cell_)), int64_t(std::floor(p[1] / cell_)), int64_t(std::floor(p[2] / cell_)))]
        .push_back(p);
  return kept;
}

}  // namespace usph::host
