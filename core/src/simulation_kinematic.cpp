// Simulation: kinematic sets (DESIGN.md, "host-side motion constraints"): the host moves them at setup and after
// each step (to where the motion is at the step's end) along a prescribed rigid motion of their setup positions, x(t) = c + T(t) + R(t) (x0 - c), with the motion's velocity
// from a central difference over 10 microseconds, so that fluids see a moving boundary and control particles a
// target velocity. Forces do not move them (integrate skips them, as pins), yet they take part in every pair sum.
// A deforming motion (set_kinematic_points) gives every particle its own position, with the same difference.
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "call.hpp"

namespace usph::core {

void Simulation::set_kinematic(int set, std::array<double, 3> center, std::function<void(double, double*, double*)> motion) {
  if (setup_done_ || prepared_) throw std::logic_error("set_kinematic after prepare");
  if (set < 0 || size_t(set) >= sets_.size()) throw std::invalid_argument("set_kinematic: no such set");
  kinematics_.push_back({set, center, std::move(motion), {}});
}

void Simulation::set_kinematic_points(int set, std::function<void(double, std::vector<std::array<double, 3>>&)> positions) {
  if (setup_done_ || prepared_) throw std::logic_error("set_kinematic_points after prepare");
  if (set < 0 || size_t(set) >= sets_.size()) throw std::invalid_argument("set_kinematic_points: no such set");
  kinematics_.push_back({set, {}, {}, std::move(positions)});
}

void Simulation::apply_point_motion(const Kinematic& k, double t) {
  constexpr double h = 1e-5;
  std::vector<std::array<double, 3>> now, before, after;
  k.points(t, now), k.points(t - h, before), k.points(t + h, after);
  const int dims = settings_.dimensions;
  const int64_t first = sets_[size_t(k.set)].first_id, n = int64_t(now.size());
  const int32_t* pins = store_.pins();
  const int32_t* set_of = store_.sets();
  const int64_t* ids = store_.ids();
  tbb::parallel_for(tbb::blocked_range<int32_t>(0, store_.size(), 4096), [&](const tbb::blocked_range<int32_t>& r) {
    for (int32_t i = r.begin(); i < r.end(); ++i) {
      if (pins[i] != 2 || set_of[i] != k.set) continue;
      const int64_t m = ids[i] - first;
      if (m < 0 || m >= n || before.size() != now.size() || after.size() != now.size())
        throw std::logic_error("set_kinematic_points: the motion gives no position for a particle of its set");
      for (int a = 0; a < dims; ++a) {
        store_.x(a)[i] = now[size_t(m)][size_t(a)];
        store_.v(a)[i] = (after[size_t(m)][size_t(a)] - before[size_t(m)][size_t(a)]) / (2.0 * h);
      }
    }
  });
}

void Simulation::apply_kinematics(double t) {
  if (kinematic_origin_ < 0) return;
  constexpr double h = 1e-5;
  const int dims = settings_.dimensions;
  const Channel& o = store_.channel(kinematic_origin_);
  const int32_t* pins = store_.pins();
  const int32_t* set_of = store_.sets();
  for (const Kinematic& k : kinematics_) {
    if (k.points) {
      apply_point_motion(k, t);
      continue;
    }
    double R[3][9], T[3][3];
    k.motion(t, R[0], T[0]);
    k.motion(t - h, R[1], T[1]);
    k.motion(t + h, R[2], T[2]);
    auto place = [&](int which, int32_t i, double* out) {
      double rel[3];
      for (int a = 0; a < 3; ++a) rel[a] = o.reals(uint32_t(a))[i] - k.center[size_t(a)];
      for (int a = 0; a < 3; ++a)
        out[a] = k.center[size_t(a)] + T[which][a] + R[which][3 * a] * rel[0] + R[which][3 * a + 1] * rel[1] +
                 R[which][3 * a + 2] * rel[2];
    };
    tbb::parallel_for(tbb::blocked_range<int32_t>(0, store_.size(), 4096), [&](const tbb::blocked_range<int32_t>& r) {
      for (int32_t i = r.begin(); i < r.end(); ++i) {
        if (pins[i] != 2 || set_of[i] != k.set) continue;
        double now[3], before[3], after[3];
        place(0, i, now), place(1, i, before), place(2, i, after);
        for (int a = 0; a < dims; ++a) {
          store_.x(a)[i] = now[a];
          store_.v(a)[i] = (after[a] - before[a]) / (2.0 * h);
        }
      }
    });
  }
}

}  // namespace usph::core
