// A particle-sampled rigid body (methods brief sec. 9): M = sum w m, centre c = sum w m x / M, body-frame inertia
// I0 = sum w m (|r0|^2 I - r0 r0^T) about c, r0 = x - c at capture. Each step, with f = m a the particle's total force
// from every behavior (gravity, fluid pressure and friction, contact):
//   F = sum w f,  tau = sum w (x - c) x f                                        (clusters stage)
//   v += dt F / M,  c += dt v,  L += dt tau,  q <- exp(omega dt) q,  omega = I(q_mid)^-1 L,  I(q) = R I0 R^T
//   x_i <- x_i + w (c + R r0_i - x_i),  v_i <- v_i + w (v + omega' x R r0_i - v_i),  omega' = I(q_new)^-1 L
// (integrate stage), q_mid = exp(omega dt / 2) q found by fixed-point iteration (the implicit midpoint rule).
// Integrating L rather than omega keeps the angular momentum of a free body exact; the rotation over the step is the
// exact exponential of the step's omega, so q stays a unit quaternion. A particle's weight w
// blends rigid motion with whatever its other behaviors did (w = 1: rigid). The new motion is committed only at
// the end of an accepted step, so a rejected step leaves the body as it was.
#include <cmath>

#include "rigid.hpp"

namespace usph_rigid {
namespace {

Eigen::Vector3d vec(const usph_real* const a[3], int32_t i) { return {a[0][i], a[1][i], a[2][i]}; }

// x_i - x_ref with minimum image on periodic axes.
Eigen::Vector3d relative(const usph_pass_context& ctx, int32_t i, int32_t ref) {
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (uint32_t a = 0; a < ctx.dimensions; ++a) r(a) = usph::sdk::delta(ctx, int(a), i, ref);
  return r;
}

template <class F>
void each_member(const usph_pass_context& ctx, int32_t k, F&& f) {
  for (int32_t e = ctx.cluster_offsets[k]; e < ctx.cluster_offsets[k + 1]; ++e) {
    const int32_t i = ctx.cluster_members[e];
    if (const double w = usph::sdk::weight(ctx, i); w > 0.0) f(i, w);
  }
}

// q turned by omega over dt: exp(omega dt) q, a unit quaternion.
Eigen::Quaterniond rotated(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega, double dt) {
  const double angle = omega.norm() * dt;
  if (angle == 0.0) return q;
  return (Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega.normalized())) * q).normalized();
}

Eigen::Matrix3d point_inertia(const Eigen::Vector3d& r, double m) {
  return m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
}

}  // namespace

Eigen::Vector3d angular_velocity(const Body& b, const Motion& m, uint32_t dimensions) {
  if (dimensions == 2) return {0.0, 0.0, b.inertia(2, 2) > 0.0 ? m.momentum(2) / b.inertia(2, 2) : 0.0};
  const Eigen::Matrix3d R = m.orientation.toRotationMatrix();
  // omega = R I0^-1 R^T L; the pseudo-inverse leaves a collinear body no spin about its axis.
  return R * b.inertia.completeOrthogonalDecomposition().solve(R.transpose() * m.momentum);
}

void capture_body(const usph_pass_context& ctx, int32_t k) {
  Body& b = instance(ctx).bodies[size_t(ctx.cluster_set[k])];
  b = Body{};
  int32_t ref = -1;
  Eigen::Vector3d first = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero(), p = Eigen::Vector3d::Zero();
  each_member(ctx, k, [&](int32_t i, double w) {
    if (ref < 0) ref = i, first = vec(ctx.position, i);
    const double m = w * ctx.mass[i];
    b.mass += m, moment += m * relative(ctx, i, ref), p += m * vec(ctx.velocity, i);
  });
  if (ref < 0 || b.mass <= 0.0) return;
  const Eigen::Vector3d shift = moment / b.mass;
  b.now.centre = first + shift;
  b.now.velocity = p / b.mass;
  double* r0[3] = {usph::sdk::data(ctx, offset, 0), usph::sdk::data(ctx, offset, 1), usph::sdk::data(ctx, offset, 2)};
  each_member(ctx, k, [&](int32_t i, double w) {
    const Eigen::Vector3d r = relative(ctx, i, ref) - shift;
    const double m = w * ctx.mass[i];
    for (int a = 0; a < 3; ++a) r0[a][i] = r(a);
    b.inertia += point_inertia(r, m);
    b.now.momentum += m * r.cross(vec(ctx.velocity, i) - b.now.velocity);
  });
  b.next = b.now;
  b.live = true;
}

void sum_forces(const usph_pass_context& ctx) {
  for (int32_t k = ctx.begin; k < ctx.end; ++k) {
    Body& b = instance(ctx).bodies[size_t(ctx.cluster_set[k])];
    b.force.setZero(), b.torque.setZero();
    if (!b.live) continue;
    const Eigen::Matrix3d R = b.now.orientation.toRotationMatrix();
    const double* r0[3] = {usph::sdk::data(ctx, offset, 0), usph::sdk::data(ctx, offset, 1),
                           usph::sdk::data(ctx, offset, 2)};
    each_member(ctx, k, [&](int32_t i, double w) {
      const Eigen::Vector3d f = w * ctx.mass[i] * vec(ctx.acceleration, i);
      b.force += f;
      b.torque += (R * vec(r0, i)).cross(f);
    });
  }
}

void move_rigidly(const usph_pass_context& ctx) {
  for (int32_t k = ctx.begin; k < ctx.end; ++k) {
    Body& b = instance(ctx).bodies[size_t(ctx.cluster_set[k])];
    if (!b.live) continue;
    Motion& n = b.next;
    n = b.now;
    n.velocity += ctx.dt * b.force / b.mass;
    n.centre += ctx.dt * n.velocity;
    n.momentum += ctx.dt * b.torque;
    // The step's rotation at the midpoint orientation (implicit midpoint by fixed-point iteration: second order, so
    // a free body's energy drifts little while its L is exact).
    Eigen::Vector3d omega = angular_velocity(b, n, ctx.dimensions);
    for (int iteration = 0; iteration < 3; ++iteration) {
      Motion half = n;
      half.orientation = rotated(b.now.orientation, omega, 0.5 * ctx.dt);
      omega = angular_velocity(b, half, ctx.dimensions);
    }
    n.orientation = rotated(b.now.orientation, omega, ctx.dt);
    const Eigen::Vector3d spin = angular_velocity(b, n, ctx.dimensions);
    const Eigen::Matrix3d R = n.orientation.toRotationMatrix();
    const double* r0[3] = {usph::sdk::data(ctx, offset, 0), usph::sdk::data(ctx, offset, 1),
                           usph::sdk::data(ctx, offset, 2)};
    each_member(ctx, k, [&](int32_t i, double w) {
      if (usph::sdk::pinned(ctx, i)) return;
      const Eigen::Vector3d r = R * vec(r0, i);
      const Eigen::Vector3d x = n.centre + r, v = n.velocity + spin.cross(r);
      for (uint32_t a = 0; a < ctx.dimensions; ++a) {
        // Minimum image: the body's centre is not wrapped, its particles are, as the host wraps them.
        double step = x(a) - ctx.position[a][i];
        if (ctx.period[a] > 0.0) step -= ctx.period[a] * std::nearbyint(step / ctx.period[a]);
        ctx.position[a][i] = usph::sdk::wrap(ctx, int(a), ctx.position[a][i] + w * step);
        ctx.velocity[a][i] += w * (v(a) - ctx.velocity[a][i]);
      }
    });
  }
}

namespace {
void put_motion(usph::sdk::StateWriter& w, const Motion& m) {
  for (const Eigen::Vector3d* v : {&m.centre, &m.velocity, &m.momentum})
    for (int a = 0; a < 3; ++a) w.put((*v)[a]);
  for (int c = 0; c < 4; ++c) w.put(m.orientation.coeffs()[c]);
}
Motion get_motion(usph::sdk::StateReader& r) {
  Motion m;
  for (Eigen::Vector3d* v : {&m.centre, &m.velocity, &m.momentum})
    for (int a = 0; a < 3; ++a) (*v)[a] = r.get<double>("a rigid body's motion");
  for (int c = 0; c < 4; ++c) m.orientation.coeffs()[c] = r.get<double>("a rigid body's orientation");
  return m;
}
}  // namespace

void Instance::save(usph::sdk::StateWriter& w) const {
  w.put(uint64_t(bodies.size()));
  for (const Body& b : bodies) {
    w.put(uint8_t(b.live));
    w.put(b.mass);
    for (int k = 0; k < 9; ++k) w.put(b.inertia.data()[k]);
    for (const Eigen::Vector3d* v : {&b.force, &b.torque})
      for (int a = 0; a < 3; ++a) w.put((*v)[a]);
    put_motion(w, b.now);
    put_motion(w, b.next);
  }
}

void Instance::load(usph::sdk::StateReader& r) {
  const uint64_t n = r.get<uint64_t>("the rigid body count");
  // Each body takes 337 bytes: a count beyond what is left is damage, refused before anything is allocated.
  if (n > r.remaining() / 337) throw std::runtime_error("rigid state: " + std::to_string(n) + " bodies in " +
                                                        std::to_string(r.remaining()) + " bytes");
  bodies.assign(size_t(n), Body{});
  for (Body& b : bodies) {
    b.live = r.get<uint8_t>("a rigid body's flag") != 0;
    b.mass = r.get<double>("a rigid body's mass");
    for (int k = 0; k < 9; ++k) b.inertia.data()[k] = r.get<double>("a rigid body's inertia");
    for (Eigen::Vector3d* v : {&b.force, &b.torque})
      for (int a = 0; a < 3; ++a) (*v)[a] = r.get<double>("a rigid body's force");
    b.now = get_motion(r);
    b.next = get_motion(r);
  }
}

}  // namespace usph_rigid
