// Rigid bodies (plugins/rigid): a free body's angular momentum and energy, a stack of boxes at rest, and a box on
// a slope that stays below the friction angle and slides above it at g (sin theta - mu cos theta).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "rigid_measures.hpp"
#include "scene_runner.hpp"

namespace {

const std::string examples = std::string(USPH_SOURCE_DIR) + "/examples/scenes/";
const std::string scenes = std::string(USPH_SOURCE_DIR) + "/tests/validation/scenes/";

// Largest change of any particle's distance to the body's first particles (a rigid body keeps them all).
double shape_change(const usph::core::Simulation& sim, const std::vector<Eigen::Vector3d>& rest) {
  const auto& ps = sim.particles();
  std::vector<Eigen::Vector3d> x(rest.size());
  for (int32_t i = 0; i < ps.size(); ++i) x[size_t(ps.ids()[i])] = {ps.x(0)[i], ps.x(1)[i], ps.x(2)[i]};
  double worst = 0.0;
  for (size_t a = 0; a < 5; ++a)
    for (size_t b = 0; b < x.size(); ++b)
      worst = std::max(worst, std::abs((x[a] - x[b]).norm() - (rest[a] - rest[b]).norm()));
  return worst;
}

}  // namespace

// A free brick with three different principal moments, spinning and drifting with no forces, over 10^4 steps:
// angular momentum about its centre to 1e-9 relative, momentum exact, kinetic energy within 1e-6 (the implicit
// midpoint rotation: 6.6e-9 measured; a first-order update drifted 9.5e-4), and every particle distance to 1e-12 m.
TEST(RigidFreeBody, KeepsAngularMomentumEnergyAndShape) {
  auto run = validation::load(scenes + "rigid_free_spin.yaml", 0.02);
  auto& sim = *run->sim;
  sim.setup();
  const auto& ps = sim.particles();
  std::vector<Eigen::Vector3d> rest(size_t(ps.size()));
  for (int32_t i = 0; i < ps.size(); ++i) rest[size_t(ps.ids()[i])] = {ps.x(0)[i], ps.x(1)[i], ps.x(2)[i]};
  const auto s0 = validation::set_motion(sim, 0);
  double worst_energy = 0.0;
  while (sim.steps() < 10000) {
    sim.advance_to(sim.time() + 0.1);
    worst_energy = std::max(worst_energy, std::abs(validation::set_motion(sim, 0).kinetic - s0.kinetic) / s0.kinetic);
  }
  const auto s1 = validation::set_motion(sim, 0);
  const double dl = (s1.angular - s0.angular).norm() / s0.angular.norm();
  const double shape = shape_change(sim, rest);
  std::printf("free brick: %d particles, %lld steps, angular momentum |L| %.6g -> %.6g (change %.2e relative), "
              "momentum change %.2e, kinetic energy worst drift %.2e, shape change %.2e m\n", int(ps.size()),
              static_cast<long long>(sim.steps()), s0.angular.norm(), s1.angular.norm(), dl,
              (s1.momentum - s0.momentum).norm() / s0.momentum.norm(), worst_energy, shape);
  EXPECT_GE(sim.steps(), 10000);
  EXPECT_LT(dl, 1e-9);
  EXPECT_LT((s1.momentum - s0.momentum).norm(), 1e-12 * s0.momentum.norm());
  EXPECT_LT(worst_energy, 1e-6);
  EXPECT_LT(shape, 1e-12);
}

// Three boxes stacked on a floor for 10 s: each stays over the one below (centres within a spacing of the
// stacked heights, no sideways drift beyond a spacing), no box sinks into the next by half a spacing, and the
// stack is at rest over the last 5 s: no box centre moves by a hundredth of a spacing. (The particles keep a
// jitter of about 1e-4 to 4e-3 m/s at contact corners; the largest is printed.)
TEST(RigidContact, StackOfThreeBoxesStaysStackedForTenSeconds) {
  auto run = validation::load(examples + "box_stack.yaml", 0.01);
  auto& sim = *run->sim;
  sim.setup();
  const int sets[3] = {validation::set_index(sim, "bottom"), validation::set_index(sim, "middle"),
                       validation::set_index(sim, "top")};
  Eigen::Vector3d start[3], middle[3] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (int b = 0; b < 3; ++b) start[b] = validation::set_motion(sim, sets[b]).centre;
  double worst_sink = 0.0, worst_drift = 0.0, late_speed = 0.0, late_motion = 0.0;
  for (int k = 1; k <= 100; ++k) {
    sim.advance_to(0.1 * k);
    for (int b = 0; b < 3; ++b) {
      const auto s = validation::set_motion(sim, sets[b]);
      // Ideal heights: resting exactly one spacing apart (particle centres), i.e. faces touching.
      worst_sink = std::max(worst_sink, (0.05 + 0.1 * b) - s.centre(1));
      worst_drift = std::max(worst_drift, std::abs(s.centre(0) - start[b](0)));
      if (k == 50) middle[b] = s.centre;
      if (k > 50) late_speed = std::max(late_speed, s.max_speed), late_motion = std::max(late_motion, (s.centre - middle[b]).norm());
    }
  }
  std::printf("box stack: %lld steps to 10 s, deepest sink below the touching heights %.3e m (%.3f d), largest "
              "sideways drift %.3e m, largest centre motion over the last 5 s %.2e m, largest particle speed then "
              "%.2e m/s\n", static_cast<long long>(sim.steps()), worst_sink, worst_sink / 0.01, worst_drift,
              late_motion, late_speed);
  EXPECT_LT(worst_sink, 0.5 * 0.01);
  EXPECT_LT(worst_drift, 0.01);
  EXPECT_LT(late_motion, 0.01 * 0.01);
}

// A block on a 20 degree slope (tilted gravity) with friction 0.5 (atan 0.5 = 26.6 degrees) stays: its centre
// moves less than a tenth of a spacing along the slope over 0.5 s after loading.
TEST(RigidFriction, BlockStaysOnASlopeBelowTheFrictionAngle) {
  auto run = validation::load(scenes + "rigid_incline_stay.yaml", 0.01);
  auto& sim = *run->sim;
  sim.setup();
  sim.advance_to(0.05);
  const double x0 = validation::set_motion(sim, 0).centre(0);
  sim.advance_to(0.5);
  const double moved = validation::set_motion(sim, 0).centre(0) - x0;
  std::printf("block on a 20 degree slope, friction 0.5: moved %.3e m along it from 0.05 to 0.5 s (%.4f d)\n", moved,
              moved / 0.01);
  EXPECT_LT(std::abs(moved), 0.1 * 0.01);
}

// The same block on a 35 degree slope slides with a = g (sin theta - mu cos theta) = 1.6088 m/s^2 within 5 %: the
// acceleration from a least-squares parabola through its centre over 0.5-2.5 s.
TEST(RigidFriction, BlockSlidesAboveTheFrictionAngleAtTheCoulombAcceleration) {
  auto run = validation::load(scenes + "rigid_incline_slide.yaml", 0.01);
  auto& sim = *run->sim;
  sim.setup();
  // Least squares x = a0 + a1 t + a2 t^2 / 2 over samples every 0.05 s.
  Eigen::MatrixXd A(41, 3);
  Eigen::VectorXd x(41);
  int row = 0;
  for (int k = 10; k <= 50; ++k, ++row) {
    sim.advance_to(0.05 * k);
    const double t = sim.time();
    A.row(row) << 1.0, t, 0.5 * t * t;
    x(row) = validation::set_motion(sim, 0).centre(0);
  }
  const Eigen::Vector3d fit = A.colPivHouseholderQr().solve(x);
  const double expected = 9.81 * (std::sin(35.0 * M_PI / 180.0) - 0.5 * std::cos(35.0 * M_PI / 180.0));
  std::printf("block on a 35 degree slope, friction 0.5: acceleration %.4f m/s^2 (Coulomb %.4f, error %+.2f %%)\n",
              fit(2), expected, 100.0 * (fit(2) - expected) / expected);
  EXPECT_NEAR(fit(2), expected, 0.05 * expected);
}

// The one solid-fluid coupling conserves momentum: a rigid body moving through water at rest in a periodic box
// (no walls, no gravity): total momentum of water and body constant to 1e-9 relative over 1,000 steps, while the
// body hands a real share of it to the water.
namespace {

// DFSPH's reaction on solids that the solids have not yet received (fluid README, "Solids"): part of the total.
Eigen::Vector3d pending_reaction(const usph::core::Simulation& sim) {
  const auto& ps = sim.particles();
  const auto id = ps.find("fluid_reaction");
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  if (!id) return sum;
  for (int a = 0; a < 3; ++a) {
    const double* J = ps.channel(*id).reals(uint32_t(a));
    for (int32_t i = 0; i < ps.size(); ++i) sum(a) += J[i];
  }
  return sum;
}

void momentum_is_constant(const std::string& scene, const char* solver) {
  auto run = validation::load(scenes + scene, 0.01);
  auto& sim = *run->sim;
  sim.setup();
  const int body = validation::set_index(sim, "body");
  const Eigen::Vector3d p0 = validation::set_motion(sim, -1).momentum, b0 = validation::set_motion(sim, body).momentum;
  double worst = 0.0, largest_pending = 0.0;
  while (sim.steps() < 1000) {
    sim.advance_to(sim.time() + 0.001);
    const Eigen::Vector3d pending = pending_reaction(sim);
    largest_pending = std::max(largest_pending, pending.norm());
    worst = std::max(worst, (validation::set_motion(sim, -1).momentum + pending - p0).norm() / p0.norm());
  }
  const Eigen::Vector3d b1 = validation::set_motion(sim, body).momentum;
  std::printf("rigid body in water (periodic box, %s): %lld steps to %.3f s, total momentum (%.6g, %.6g) kg m/s per "
              "m, largest relative change %.2e (largest reaction pending %.2e); the body's momentum (%.4g, %.4g) -> "
              "(%.4g, %.4g)\n",
              solver, static_cast<long long>(sim.steps()), sim.time(), p0(0), p0(1), worst, largest_pending, b0(0),
              b0(1), b1(0), b1(1));
  EXPECT_GE(sim.steps(), 1000);
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(b1.norm(), 0.9 * b0.norm()) << "the body gave the water no momentum: no coupling";
}

}  // namespace

TEST(RigidFluidCoupling, TotalMomentumIsConstantOverAThousandSteps) {
  momentum_is_constant("rigid_fluid_momentum.yaml", "wcsph");
}

// The same with DFSPH, whose solves push the body through the reaction of their boundary terms. The total counts
// the reaction the body has yet to receive (the constant-density solve's reaches it a step late).
TEST(RigidFluidCoupling, DfsphTotalMomentumIsConstantOverAThousandSteps) {
  momentum_is_constant("rigid_fluid_momentum_dfsph.yaml", "dfsph");
}

// Half rigid, half water (rigid_half_water_momentum.yaml): the blend keeps the total momentum, and the rigid half
// holds the body's shape. The shape is measured as the largest distance of a body particle from where the body's
// rigid motion would put it (its initial offset from the centre, rotated by the least-squares rotation), against the
// same body carrying water alone (weight 0 of rigid). Each step the rigid half moves a particle halfway back to that
// place, so at these steps the half-rigid body keeps its shape to well under a spacing while the water blob does not.
namespace {
double shape_deviation(const usph::core::Simulation& sim, int set, const std::vector<Eigen::Vector2d>& start) {
  const auto& ps = sim.particles();
  std::vector<Eigen::Vector2d> now;
  std::vector<size_t> which;
  // The box is periodic (0.4 m): each position as the minimum image about the set's first particle.
  const double period = 0.4;
  Eigen::Vector2d first(0.0, 0.0);
  for (int32_t i = 0; i < ps.size(); ++i) {
    if (ps.sets()[i] != set) continue;
    Eigen::Vector2d x(ps.x(0)[i], ps.x(1)[i]);
    if (now.empty()) first = x;
    for (int a = 0; a < 2; ++a) x(a) = first(a) + (x(a) - first(a)) - period * std::nearbyint((x(a) - first(a)) / period);
    now.push_back(x), which.push_back(size_t(ps.ids()[i]));
  }
  // The start is indexed by global id; centroids, then the least-squares rotation angle (2D Procrustes).
  Eigen::Vector2d c0 = Eigen::Vector2d::Zero(), c1 = Eigen::Vector2d::Zero();
  for (size_t k = 0; k < now.size(); ++k) c0 += start[which[k]], c1 += now[k];
  c0 /= double(now.size()), c1 /= double(now.size());
  double sxx = 0.0, sxy = 0.0;
  for (size_t k = 0; k < now.size(); ++k) {
    const Eigen::Vector2d a = start[which[k]] - c0, b = now[k] - c1;
    sxx += a.dot(b), sxy += a.x() * b.y() - a.y() * b.x();
  }
  const double th = std::atan2(sxy, sxx);
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(th).toRotationMatrix();
  double worst = 0.0;
  for (size_t k = 0; k < now.size(); ++k) worst = std::max(worst, (now[k] - c1 - R * (start[which[k]] - c0)).norm());
  return worst;
}

double run_blend(const std::string& scene, double rigid_weight, double& momentum_change) {
  auto run = validation::load(scenes + scene, 0.01, [&](usph::host::SceneSpec& s) {
    for (auto& set : s.sets)
      if (set.name == "body")
        for (auto& u : set.behaviors) u.weight = u.name == "body" ? rigid_weight : 1.0 - rigid_weight;
  });
  auto& sim = *run->sim;
  sim.setup();
  const int body = validation::set_index(sim, "body");
  const auto& ps = sim.particles();
  std::vector<Eigen::Vector2d> start(size_t(ps.size()));
  for (int32_t i = 0; i < ps.size(); ++i) start[size_t(ps.ids()[i])] = {ps.x(0)[i], ps.x(1)[i]};
  const Eigen::Vector3d p0 = validation::set_motion(sim, -1).momentum;
  momentum_change = 0.0;
  while (sim.steps() < 1000) {
    sim.advance_to(sim.time() + 0.001);
    momentum_change = std::max(momentum_change, (validation::set_motion(sim, -1).momentum - p0).norm() / p0.norm());
  }
  return shape_deviation(sim, body, start);
}
}  // namespace

TEST(RigidBlend, HalfRigidHalfWaterBodyConservesMomentumAndHoldsItsShape) {
  double dp_half = 0.0, dp_water = 0.0;
  const double half = run_blend("rigid_half_water_momentum.yaml", 0.5, dp_half);
  const double water = run_blend("rigid_half_water_momentum.yaml", 0.0, dp_water);
  std::printf("half-rigid body in water, 1000 steps: largest relative momentum change %.2e (water alone %.2e); "
              "largest particle offset from the body's rigid motion %.3e m (%.3f d), the same body of water alone "
              "%.3e m (%.3f d)\n", dp_half, dp_water, half, half / 0.01, water, water / 0.01);
  EXPECT_LT(dp_half, 1e-9);
  EXPECT_LT(half, 0.1 * 0.01) << "the rigid half did not hold the shape";
  EXPECT_GT(water, 3.0 * half) << "the water alone kept the shape as well: the comparison shows nothing";
}

namespace {

bool fine() { return std::getenv("USPH_FINE") != nullptr; }

// The water's surface far from the plank (mean top of the fluid columns at |x| > 0.5 m, plus d/2) minus the
// plank's bottom (its centre of mass minus half its 0.2 m height: upright, as the test checks).
double draft(const usph::core::Simulation& sim, int box, double d) {
  const auto& ps = sim.particles();
  double top_left = -INFINITY, top_right = -INFINITY;
  for (int32_t i = 0; i < ps.size(); ++i) {
    if (ps.sets()[i] == box || sim.sets()[size_t(ps.sets()[i])].boundary) continue;
    const double x = ps.x(0)[i], y = ps.x(1)[i];
    if (x < -0.5) top_left = std::max(top_left, y);
    if (x > 0.5) top_right = std::max(top_right, y);
  }
  return 0.5 * (top_left + top_right) + 0.5 * d - (validation::set_motion(sim, box).centre(1) - 0.1);
}

// How far the plank leans: its particles' height range over the upright one (0.2 m - d).
double lean(const usph::core::Simulation& sim, int box, double d) {
  const auto& ps = sim.particles();
  double lo = INFINITY, hi = -INFINITY;
  for (int32_t i = 0; i < ps.size(); ++i)
    if (ps.sets()[i] == box) lo = std::min(lo, ps.x(1)[i]), hi = std::max(hi, ps.x(1)[i]);
  return hi - lo - (0.2 - d);
}

void floats_at_the_archimedes_draft(double density, double spacing, const std::string& solver = "") {
  const std::string suffix = solver.empty() ? "" : "_" + solver;
  auto run = validation::load(scenes + "floating_box_" + std::to_string(int(density)) + suffix + ".yaml", spacing);
  auto& sim = *run->sim;
  sim.setup();
  const int box = validation::set_index(sim, "box");
  const double expected = density / 1000.0 * 0.2, end = 4.0;
  sim.advance_to(end - 1.0);
  double sum = 0.0, lo = INFINITY, hi = -INFINITY;
  int n = 0;
  for (int k = 1; k <= 100; ++k, ++n) {
    sim.advance_to(end - 1.0 + 0.01 * k);
    const double D = draft(sim, box, spacing);
    sum += D, lo = std::min(lo, D), hi = std::max(hi, D);
  }
  const double mean = sum / n, tilt = lean(sim, box, spacing);
  std::printf("floating plank %.0f kg/m^3 (%s): d = %g m, %lld steps, draft over the last second %.4f m "
              "(range %.4f-%.4f), "
              "Archimedes %.4f m, error %+.4f m (%.2f d); lean at the end %.4f m\n", density,
              solver.empty() ? "wcsph" : solver.c_str(), spacing,
              static_cast<long long>(sim.steps()), mean, lo, hi, expected, mean - expected, (mean - expected) / spacing,
              tilt);
  EXPECT_NEAR(mean, expected, spacing);
  EXPECT_LT(tilt, 0.5 * spacing) << "the plank did not float upright";
}

void neutral_box_stays(double spacing) {
  auto run = validation::load(scenes + "floating_box_1000.yaml", spacing);
  auto& sim = *run->sim;
  sim.setup();
  const int box = validation::set_index(sim, "box");
  const double y0 = validation::set_motion(sim, box).centre(1);
  double worst = 0.0;
  for (int k = 1; k <= 60; ++k) {
    sim.advance_to(0.05 * k);
    worst = std::max(worst, std::abs(validation::set_motion(sim, box).centre(1) - y0));
  }
  std::printf("neutral plank 1000 kg/m^3: d = %g m, %lld steps, largest rise or sink over 3 s %.4f m (%.2f d)\n", spacing,
              static_cast<long long>(sim.steps()), worst, worst / spacing);
  EXPECT_LT(worst, spacing);
}

}  // namespace

// Floating: planks (0.6 x 0.2 m) of 500 and 800 kg/m^3 settle upright to the draft (rho_b / rho_f) H_b within a
// spacing (mean over the last of 4 s); one of the water's density neither rises nor sinks by a spacing over 3 s.
// Coarse: 10 particles across the plank's height; fine: 20. The default suite floats the half-density plank; the
// other two at the coarse spacing (50 s of CI between them) run with the fine ones.
TEST(RigidFloating, HalfDensityBoxFloatsAtTheArchimedesDraft) { floats_at_the_archimedes_draft(500, 0.02); }
// With DFSPH the water pushes the plank through the reaction of its solves' boundary terms (1,422 steps against
// WCSPH's 22,584: the plank touches nothing, so the rigid contact bound stays out of the step).
TEST(RigidFloating, DfsphHalfDensityBoxFloatsAtTheArchimedesDraft) {
  floats_at_the_archimedes_draft(500, 0.02, "dfsph");
}
TEST(RigidFloatingFine, BoxOfDensity800FloatsAtTheArchimedesDraft) {
  if (!fine()) GTEST_SKIP() << "set USPH_FINE=1 (ctest -L validation_fine)";
  floats_at_the_archimedes_draft(800, 0.02);
}
TEST(RigidFloatingFine, BoxOfTheWatersDensityNeitherRisesNorSinks) {
  if (!fine()) GTEST_SKIP() << "set USPH_FINE=1 (ctest -L validation_fine)";
  neutral_box_stays(0.02);
}
TEST(RigidFloatingFine, BoxesFloatAtTheArchimedesDraftFine) {
  if (!fine()) GTEST_SKIP() << "set USPH_FINE=1 (ctest -L validation_fine)";
  floats_at_the_archimedes_draft(500, 0.01);
  floats_at_the_archimedes_draft(800, 0.01);
  neutral_box_stays(0.01);
}

// A rigid body and a set carrying `contact` (an elastic block) touch: thrown at each other at 0.5 m/s with nothing
// else between them, they bounce apart. Total momentum stays at 0 to 1e-9 of one body's, no particle of one comes
// within half a spacing of the other's, and at 0.4 s (long after the contact) both centres move apart, each at least
// 0.1 m/s (restitution 0.5 of the contact law; the block keeps some of it as vibration).
TEST(RigidContact, ARigidBodyAndAnElasticContactSetBounceApart) {
  auto run = validation::load(scenes + "rigid_meets_elastic.yaml", 0.01);
  auto& sim = *run->sim;
  sim.setup();
  const auto& ps = sim.particles();
  const int box = validation::set_index(sim, "box");
  // Fetched after each advance: sorting swaps a channel's buffer.
  auto masses = [&]() { return ps.channel(ps.mass).reals(); };
  auto centre_velocity = [&](bool of_box) {
    const double* m = masses();
    double M = 0.0, p = 0.0;
    for (int32_t i = 0; i < ps.size(); ++i)
      if ((ps.sets()[i] == box) == of_box) M += m[i], p += m[i] * ps.v(0)[i];
    return p / M;
  };
  double M_box = 0.0, worst_momentum = 0.0, closest = INFINITY;
  for (int32_t i = 0; i < ps.size(); ++i)
    if (ps.sets()[i] == box) M_box += masses()[i];
  for (int k = 1; k <= 400; ++k) {
    sim.advance_to(0.001 * k);
    const double* m = masses();
    double px = 0.0, py = 0.0;
    for (int32_t i = 0; i < ps.size(); ++i) px += m[i] * ps.v(0)[i], py += m[i] * ps.v(1)[i];
    worst_momentum = std::max(worst_momentum, std::hypot(px, py));
    for (int32_t i = 0; i < ps.size(); ++i)
      for (int32_t j = 0; j < ps.size(); ++j)
        if (ps.sets()[i] == box && ps.sets()[j] != box)
          closest = std::min(closest, std::hypot(ps.x(0)[i] - ps.x(0)[j], ps.x(1)[i] - ps.x(1)[j]));
  }
  const double v_box = centre_velocity(true), v_block = centre_velocity(false);
  std::printf("rigid box meets rubber block: %lld steps, closest pair %.3f d, largest |momentum| %.2e of M v, centre "
              "velocities at 0.4 s: box %.4f m/s, block %.4f m/s\n", static_cast<long long>(sim.steps()),
              closest / 0.01, worst_momentum / (M_box * 0.5), v_box, v_block);
  EXPECT_LT(worst_momentum, 1e-9 * M_box * 0.5);
  EXPECT_GT(closest, 0.5 * 0.01);
  EXPECT_LT(v_box, -0.1);
  EXPECT_GT(v_block, 0.1);
}
