// A set's initial velocity from expressions in x, y, z and its pinned region (scene keys velocity and pinned).
#include <gtest/gtest.h>

#include <cmath>

#include "../validation/scene_runner.hpp"

namespace {
const std::string scene_file = std::string(USPH_SOURCE_DIR) + "/tests/scenes/set_motion_2d.yaml";
}

// Particles outside the pinned box start with v = (0.1 x, 0.05 sin(pi x / 0.2) - y^2) of their initial position
// and keep it (no forces); those inside (x <= 0.03) stay where they are with zero velocity.
TEST(SetMotion, ExpressionVelocityAndPinnedRegion) {
  auto run = validation::load(scene_file, 0.01);
  auto& sim = *run->sim;
  sim.setup();
  const auto& ps = sim.particles();
  std::vector<std::array<double, 3>> x0(size_t(ps.size()));
  for (int32_t i = 0; i < ps.size(); ++i) x0[size_t(ps.ids()[i])] = {ps.x(0)[i], ps.x(1)[i], 0.0};
  sim.advance_to(0.5);
  int pinned = 0, moving = 0;
  for (int32_t i = 0; i < ps.size(); ++i) {
    const auto& p = x0[size_t(ps.ids()[i])];
    if (p[0] <= 0.03) {
      ++pinned;
      EXPECT_EQ(ps.pins()[i], 1);
      EXPECT_EQ(ps.x(0)[i], p[0]);
      EXPECT_EQ(ps.x(1)[i], p[1]);
      EXPECT_EQ(ps.v(0)[i], 0.0);
      EXPECT_EQ(ps.v(1)[i], 0.0);
    } else {
      ++moving;
      EXPECT_EQ(ps.pins()[i], 0);
      const double vx = 0.1 * p[0], vy = 0.05 * std::sin(M_PI * p[0] / 0.2) - p[1] * p[1];
      EXPECT_NEAR(ps.v(0)[i], vx, 1e-15);
      EXPECT_NEAR(ps.v(1)[i], vy, 1e-15);
      EXPECT_NEAR(ps.x(0)[i], p[0] + 0.5 * vx, 1e-12);
      EXPECT_NEAR(ps.x(1)[i], p[1] + 0.5 * vy, 1e-12);
    }
  }
  EXPECT_EQ(pinned, 3 * 2);  // x = 0.005, 0.015, 0.025 in two rows
  EXPECT_EQ(moving, 17 * 2);
}

// Overlapping shapes: a later set keeps only its points at least d from an earlier set's particles. The disc keeps
// all its points; the bar loses those within d of the disc's; no pair is closer than d (less a hair).
TEST(SetOverlap, ALaterSetKeepsOnlyThePointsEarlierSetsDoNotHold) {
  auto run = validation::load(std::string(USPH_SOURCE_DIR) + "/tests/scenes/overlapping_sets_2d.yaml", 0.01);
  const auto& sim = *run->sim;
  const auto& ps = sim.particles();
  const auto disc = usph::host::sample_shape(run->scene.sets[0].shape, 2, 0.01);
  const auto bar = usph::host::sample_shape(run->scene.sets[1].shape, 2, 0.01);
  int disc_n = 0, bar_n = 0;
  for (int32_t i = 0; i < ps.size(); ++i) (ps.sets()[i] == 0 ? disc_n : bar_n)++;
  double closest = INFINITY;
  for (int32_t i = 0; i < ps.size(); ++i)
    for (int32_t j = i + 1; j < ps.size(); ++j)
      closest = std::min(closest, std::hypot(ps.x(0)[i] - ps.x(0)[j], ps.x(1)[i] - ps.x(1)[j]));
  int bar_outside = 0;
  for (const auto& p : bar) {
    bool near = false;
    for (const auto& q : disc) near = near || std::hypot(p[0] - q[0], p[1] - q[1]) < 0.00999;
    bar_outside += near ? 0 : 1;
  }
  std::printf("overlapping sets: disc %d of %zu points, bar %d of %zu (%d at least d from the disc's), closest pair %.4f m\n",
              disc_n, disc.size(), bar_n, bar.size(), bar_outside, closest);
  EXPECT_EQ(disc_n, int(disc.size()));
  EXPECT_EQ(bar_n, bar_outside);
  EXPECT_LT(bar_n, int(bar.size()));
  EXPECT_GE(closest, 0.00999);
}

// pinned: {until: T}: the particles keep their place to T, then fall from rest: at 0.5 s they are
// g (0.5 - 0.25)^2 / 2 below (within g t dt, twice the symplectic-Euler error g t dt / 2) with speed g (0.5 - 0.25).
TEST(SetMotion, PinsReleasedAtTheirTimeLetTheBlockFallFromRest) {
  auto run = validation::load(std::string(USPH_SOURCE_DIR) + "/tests/scenes/pinned_until_2d.yaml", 0.01);
  auto& sim = *run->sim;
  sim.setup();
  const auto& ps = sim.particles();
  std::vector<double> y0(size_t(ps.size()));
  for (int32_t i = 0; i < ps.size(); ++i) y0[size_t(ps.ids()[i])] = ps.x(1)[i];
  sim.advance_to(0.25);
  for (int32_t i = 0; i < ps.size(); ++i) EXPECT_EQ(ps.x(1)[i], y0[size_t(ps.ids()[i])]);
  const int64_t steps = sim.steps();
  sim.advance_to(0.5);
  // Symplectic Euler falls g t dt / 2 further than g t^2 / 2 at a constant dt: bound it with the mean step.
  const double t = 0.25, drop = 0.5 * 9.81 * t * t, dt = t / double(sim.steps() - steps);
  for (int32_t i = 0; i < ps.size(); ++i) {
    EXPECT_EQ(ps.pins()[i], 0);
    EXPECT_NEAR(ps.v(1)[i], -9.81 * t, 1e-9);
    EXPECT_NEAR(y0[size_t(ps.ids()[i])] - ps.x(1)[i], drop, 9.81 * t * dt);
  }
}

// `cut` on a shape: the 20 x 20 points of a 0.2 m box at d = 1 cm lose the 80 inside a 5 cm disc at its centre and
// the 10 inside a 2 x 5 cm box at its top-left corner (boundaries included); no kept point lies in either.
TEST(ShapeCut, LeavesOutThePointsInsideItsBoxesAndSpheres) {
  usph::host::ShapeSpec sh;
  sh.kind = usph::host::ShapeSpec::Kind::box;
  sh.min = {0.0, 0.0, 0.0}, sh.max = {0.2, 0.2, 0.0};
  EXPECT_EQ(usph::host::sample_shape(sh, 2, 0.01).size(), 400u);
  usph::host::ShapeSpec disc, corner;
  disc.kind = usph::host::ShapeSpec::Kind::sphere;
  disc.center = {0.1, 0.1, 0.0}, disc.radius = 0.05;
  corner.kind = usph::host::ShapeSpec::Kind::box;
  corner.min = {-1.0, 0.15, 0.0}, corner.max = {0.02, 1.0, 0.0};
  sh.cuts = {disc, corner};
  const auto kept = usph::host::sample_shape(sh, 2, 0.01);
  EXPECT_EQ(kept.size(), 400u - 80u - 10u);
  for (const auto& p : kept) {
    EXPECT_GT(std::hypot(p[0] - 0.1, p[1] - 0.1), 0.05);
    EXPECT_FALSE(p[0] <= 0.02 && p[1] >= 0.15);
  }
}
