// Shared by the rigid-body validation tests: per-set centre of mass, momentum, angular momentum and kinetic energy
// on a built Simulation.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "usph/core/simulation.hpp"

namespace validation {

struct SetMotion {
  double mass = 0.0, kinetic = 0.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), momentum = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();  // about the centre of mass
  double lowest = INFINITY, max_speed = 0.0;
};

// Sums over the particles of set `set` (every non-boundary set with set < 0).
inline SetMotion set_motion(const usph::core::Simulation& sim, int set) {
  const auto& ps = sim.particles();
  const double* m = ps.channel(ps.mass).reals();
  auto in = [&](int32_t i) { return set < 0 ? !sim.sets()[size_t(ps.sets()[i])].boundary : ps.sets()[i] == set; };
  SetMotion s;
  for (int32_t i = 0; i < ps.size(); ++i) {
    if (!in(i)) continue;
    const Eigen::Vector3d x(ps.x(0)[i], ps.x(1)[i], ps.x(2)[i]), v(ps.v(0)[i], ps.v(1)[i], ps.v(2)[i]);
    s.mass += m[i], s.centre += m[i] * x, s.momentum += m[i] * v, s.kinetic += 0.5 * m[i] * v.squaredNorm();
    s.lowest = std::min(s.lowest, x(1)), s.max_speed = std::max(s.max_speed, v.norm());
  }
  s.centre /= s.mass;
  for (int32_t i = 0; i < ps.size(); ++i) {
    if (!in(i)) continue;
    const Eigen::Vector3d x(ps.x(0)[i], ps.x(1)[i], ps.x(2)[i]), v(ps.v(0)[i], ps.v(1)[i], ps.v(2)[i]);
    s.angular += m[i] * (x - s.centre).cross(v);
  }
  return s;
}

}  // namespace validation
