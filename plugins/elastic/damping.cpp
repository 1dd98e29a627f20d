// Damping of motion relative to each body's rigid motion (`damping`, 1/s), in the integrate-stage hook. A body is a
// set of particles joined by bonds (union-find over elastic_bonds). Its rigid motion is the velocity field
// V + omega x (x - c) with the body's momentum and angular momentum about its centre of mass c (omega = I^-1 L), or
// zero when the body holds a pinned particle (an anchored body has no rigid motion). Each particle's velocity
// relative to it decays exactly over the step: v <- v_rigid + (v - v_rigid) exp(-w gamma dt). With a uniform w gamma
// over a body this removes no momentum and no angular momentum (the relative field carries neither), and every
// vibration mode of the body decays as exp(-gamma t / 2), like mass-proportional Rayleigh damping but Galilean and
// rotation invariant. The decay is exact, so it limits no time step. Serial: O(N + bonds) per step.
#include <cmath>

#include "elastic.hpp"

namespace usph_elastic {
namespace {

// Sums per body, in `BodySums::sums`: mass, m e (3), m c (3), m v (3), m e x v (3), m c e^T (9), pinned; e: position
// at the step's end, c: at its middle, both relative to the body's root.
constexpr int stride = 23;

int32_t find(std::vector<int32_t>& parent, int32_t i) {
  while (parent[size_t(i)] != i) i = parent[size_t(i)] = parent[size_t(parent[size_t(i)])];
  return i;
}

bool damped(const usph_pass_context& ctx, int32_t i) {
  return usph::sdk::weight(ctx, i) > 0.0 && usph::sdk::data(ctx, state)[i] != 0;
}

// The root of each body and the dense index of each root; returns the number of bodies.
int32_t label_bodies(const usph_pass_context& ctx, BodySums& b) {
  const int32_t n = ctx.particle_count;
  b.parent.assign(size_t(n), -1);
  b.body.assign(size_t(n), -1);
  for (int32_t i = 0; i < n; ++i)
    if (damped(ctx, i)) b.parent[size_t(i)] = i;
  const auto B = usph::sdk::data(ctx, bonds);
  for (int32_t i = 0; i < n; ++i) {
    if (b.parent[size_t(i)] < 0) continue;
    for (int32_t e = B.begin(i); e < B.end(i); ++e) {
      const int32_t j = B.at()[e];
      if (b.parent[size_t(j)] < 0) continue;
      const int32_t ri = find(b.parent, i), rj = find(b.parent, j);
      if (ri != rj) b.parent[size_t(std::max(ri, rj))] = std::min(ri, rj);
    }
  }
  int32_t count = 0;
  for (int32_t i = 0; i < n; ++i)
    if (b.parent[size_t(i)] >= 0 && find(b.parent, i) == i) b.body[size_t(i)] = count++;
  return count;
}

// Position of i relative to its body's root (minimum image on periodic axes) at the step's end, or at its middle
// x - dt v / 2: symplectic Euler's v is the velocity over the step, so a rigid rotation is rigid about the midpoint
// positions (about the end it shows a radial part omega^2 r dt / 2, which damping would pull in: measured, it
// shrank a spinning square's centrifugal stretch by 1 % at gamma dt = 0.02).
Eigen::Vector3d offset(const usph_pass_context& ctx, int32_t i, int32_t root, bool middle) {
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  const double back = middle ? 0.5 * ctx.dt : 0.0;
  for (uint32_t a = 0; a < ctx.dimensions; ++a)
    r(a) = usph::sdk::delta(ctx, int(a), i, root) - back * (ctx.velocity[a][i] - ctx.velocity[a][root]);
  return r;
}

Eigen::Vector3d velocity(const usph_pass_context& ctx, int32_t i) {
  return {ctx.velocity[0][i], ctx.velocity[1][i], ctx.velocity[2][i]};
}

void accumulate(const usph_pass_context& ctx, BodySums& b) {
  for (int32_t i = 0; i < ctx.particle_count; ++i) {
    if (b.parent[size_t(i)] < 0) continue;
    const int32_t root = find(b.parent, i);
    double* s = &b.sums[size_t(stride) * size_t(b.body[size_t(root)])];
    const double m = ctx.mass[i];
    const Eigen::Vector3d e = offset(ctx, i, root, false), c = offset(ctx, i, root, true), v = velocity(ctx, i);
    const Eigen::Vector3d l = m * e.cross(v);
    s[0] += m;
    for (int a = 0; a < 3; ++a) s[1 + a] += m * e(a), s[4 + a] += m * c(a), s[7 + a] += m * v(a), s[10 + a] += l(a);
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q) s[13 + 3 * r + q] += m * c(r) * e(q);
    if (usph::sdk::pinned(ctx, i)) s[22] = 1.0;
  }
}

struct Rigid {
  Eigen::Vector3d centre, velocity, omega;  // centre of mass at the step's middle, relative to the root
};

// The body's rigid motion V + omega x (c - c_mid): V = p / M, and omega such that the field carries the body's
// angular momentum about its centre at the step's end, sum m e x (omega x c) = L, so that damping what differs
// from it keeps momentum and angular momentum exactly. The matrix is the inertia tensor up to O(dt).
Rigid rigid_motion(const double* s) {
  if (s[22] != 0.0) return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  const double M = s[0];
  const Eigen::Vector3d ce = Eigen::Vector3d(s[1], s[2], s[3]) / M, cm = Eigen::Vector3d(s[4], s[5], s[6]) / M;
  const Eigen::Vector3d V = Eigen::Vector3d(s[7], s[8], s[9]) / M;
  const Eigen::Vector3d L = Eigen::Vector3d(s[10], s[11], s[12]) - M * ce.cross(V);
  Eigen::Matrix3d ce_t;
  ce_t << s[13], s[14], s[15], s[16], s[17], s[18], s[19], s[20], s[21];
  ce_t -= M * cm * ce.transpose();
  const Eigen::Matrix3d J = ce_t.trace() * Eigen::Matrix3d::Identity() - ce_t;
  // The pseudo-inverse: a body of collinear particles has no inertia about its axis, and no spin there.
  return {cm, V, J.completeOrthogonalDecomposition().solve(L)};
}

}  // namespace

void damp_relative_motion(const usph_pass_context& ctx) {
  bool any = false;
  for (int32_t i = 0; i < ctx.particle_count && !any; ++i)
    any = usph::sdk::get(ctx, damping, i) > 0.0 && damped(ctx, i);
  if (!any || ctx.dt <= 0.0) return;
  BodySums& b = static_cast<Instance*>(ctx.instance)->bodies;
  const int32_t count = label_bodies(ctx, b);
  b.sums.assign(size_t(stride) * size_t(count), 0.0);
  accumulate(ctx, b);
  // Each body's sums are replaced by its rigid motion, centre (0-2), velocity (3-5), omega (6-8), and its root's
  // velocity before any update (9-11), which the midpoint offsets below need.
  for (int32_t i = 0; i < ctx.particle_count; ++i) {
    if (b.parent[size_t(i)] != i) continue;
    double* s = &b.sums[size_t(stride) * size_t(b.body[size_t(i)])];
    const Rigid body = rigid_motion(s);
    for (int a = 0; a < 3; ++a)
      s[a] = body.centre(a), s[3 + a] = body.velocity(a), s[6 + a] = body.omega(a), s[9 + a] = ctx.velocity[a][i];
  }
  for (int32_t i = 0; i < ctx.particle_count; ++i) {
    if (b.parent[size_t(i)] < 0 || usph::sdk::pinned(ctx, i)) continue;
    const int32_t root = find(b.parent, i);
    const double* s = &b.sums[size_t(stride) * size_t(b.body[size_t(root)])];
    const Eigen::Vector3d centre(s[0], s[1], s[2]), V(s[3], s[4], s[5]), omega(s[6], s[7], s[8]);
    Eigen::Vector3d mid = Eigen::Vector3d::Zero();
    for (uint32_t a = 0; a < ctx.dimensions; ++a)
      mid(a) = usph::sdk::delta(ctx, int(a), i, root) - 0.5 * ctx.dt * (ctx.velocity[a][i] - s[9 + a]);
    const Eigen::Vector3d rigid = V + omega.cross(mid - centre);
    const double keep = std::exp(-usph::sdk::weight(ctx, i) * usph::sdk::get(ctx, damping, i) * ctx.dt);
    const Eigen::Vector3d v = rigid + keep * (velocity(ctx, i) - rigid);
    for (uint32_t a = 0; a < ctx.dimensions; ++a) ctx.velocity[a][i] = v(a);
  }
}

}  // namespace usph_elastic
