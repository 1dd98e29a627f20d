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
