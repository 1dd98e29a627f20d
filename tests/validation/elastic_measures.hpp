// Shared by the elastic validation tests: energies, stresses and particle lookups on a built Simulation.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "usph/core/simulation.hpp"

namespace validation {

inline const double* real_channel(const usph::core::Simulation& sim, const std::string& name, uint32_t c = 0) {
  const auto& ps = sim.particles();
  return ps.channel(*ps.find(name)).reals(c);
}

inline double kinetic_energy(const usph::core::Simulation& sim) {
  const auto& ps = sim.particles();
  const double* m = ps.channel(ps.mass).reals();
  double e = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i)
    for (int a = 0; a < 3; ++a) e += 0.5 * m[i] * ps.v(a)[i] * ps.v(a)[i];
  return e;
}

// Stored elastic energy sum V0 Psi (J, or J per metre of depth in 2D), from the last deformation pass.
inline double elastic_energy(const usph::core::Simulation& sim) {
  const double* psi = real_channel(sim, "elastic_energy_density");
  const double* V0 = real_channel(sim, "elastic_volume");
  double e = 0.0;
  for (int32_t i = 0; i < sim.particles().size(); ++i) e += V0[i] * psi[i];
  return e;
}

// First Piola-Kirchhoff stress of particle i from the channels: P = (w V0 P) / V0 (D x D block; w = 1 in the tests).
inline Eigen::Matrix3d piola_stress(const usph::core::Simulation& sim, int32_t i, int dims) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  for (int r = 0; r < dims; ++r)
    for (int c = 0; c < dims; ++c) A(r, c) = real_channel(sim, "elastic_force_matrix", uint32_t(3 * r + c))[i];
  return A / real_channel(sim, "elastic_volume")[i];
}

// Index now of the particle with global id `id`.
inline int32_t index_of(const usph::core::Simulation& sim, int64_t id) {
  const auto& ps = sim.particles();
  for (int32_t i = 0; i < ps.size(); ++i)
    if (ps.ids()[i] == id) return i;
  return -1;
}

// Global id of the particle nearest to p.
inline int64_t nearest_id(const usph::core::Simulation& sim, double x, double y, double z = 0.0) {
  const auto& ps = sim.particles();
  int32_t best = 0;
  double bd = INFINITY;
  for (int32_t i = 0; i < ps.size(); ++i) {
    const double d = std::hypot(ps.x(0)[i] - x, ps.x(1)[i] - y, ps.x(2)[i] - z);
    if (d < bd) bd = d, best = i;
  }
  return ps.ids()[best];
}

}  // namespace validation
