// Sand (plugins/sand): the planar granular column collapse at aspect ratio 2 against the experimental runout band;
// the deposit is at rest (the largest speed under 1 % of sqrt(g H0)) and keeps its front and slope afterwards (2 s in
// the default suite, 10 s in the fine one).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "scene_runner.hpp"

namespace {

const std::string examples = std::string(USPH_SOURCE_DIR) + "/examples/scenes/";
bool fine() { return std::getenv("USPH_FINE") != nullptr; }

struct Deposit {
  double runout, height, max_speed, speed_99, angle;  // m, m, m/s, m/s, degrees
};

// The runout is the 99th percentile of the sand's x (the front, less stray grains), plus d/2; the height is the
// highest grain plus d/2; the angle is the mean slope of the surface between 20 % and 80 % of the runout.
Deposit deposit(const usph::core::Simulation& sim, int set, double d) {
  const auto& ps = sim.particles();
  std::vector<double> xs, speeds;
  double top = -INFINITY, vmax = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i) {
    if (ps.sets()[i] != set) continue;
    xs.push_back(ps.x(0)[i]);
    top = std::max(top, ps.x(1)[i]);
    speeds.push_back(std::hypot(ps.v(0)[i], ps.v(1)[i]));
    vmax = std::max(vmax, speeds.back());
  }
  std::sort(xs.begin(), xs.end());
  std::sort(speeds.begin(), speeds.end());
  const double runout = xs[size_t(0.99 * double(xs.size() - 1))] + 0.5 * d;
  // Surface height in columns of width 2d at 20 % and 80 % of the runout.
  auto surface = [&](double x) {
    double y = 0.0;
    for (int32_t i = 0; i < ps.size(); ++i)
      if (ps.sets()[i] == set && std::abs(ps.x(0)[i] - x) < d) y = std::max(y, ps.x(1)[i] + 0.5 * d);
    return y;
  };
  const double x1 = 0.2 * runout, x2 = 0.8 * runout;
  return {runout, top + 0.5 * d, vmax, speeds[size_t(0.99 * double(speeds.size() - 1))],
          std::atan2(surface(x1) - surface(x2), x2 - x1) * 180.0 / M_PI};
}

// The deposit for `more` seconds after the collapse (1.5 s): the issue asks that it is static (the largest speed
// under 1 % of sqrt(g H0)) and keeps its front and slope (no creep below the friction angle). Asserted: the speed,
// the front within a quarter of a spacing and the slope within 0.5 degrees.
void check_rest(usph::core::Simulation& sim, int column, double spacing, const Deposit& a, double more) {
  const double scale = std::sqrt(9.81 * 0.2);
  sim.advance_to(1.5 + more);
  const Deposit b = deposit(sim, column, spacing);
  std::printf("deposit after %g s more: runout %.4f m (moved %.2e m), height %.4f m (moved %.2e m), slope %.1f deg "
              "(was %.1f), 99th-percentile speed %.2e m/s (%.2f %% of sqrt(g H0)), the largest %.2e m/s (%.2f %%)\n",
              more, b.runout, b.runout - a.runout, b.height, b.height - a.height, b.angle, a.angle, b.speed_99,
              100.0 * b.speed_99 / scale, b.max_speed, 100.0 * b.max_speed / scale);
  EXPECT_LT(std::abs(b.runout - a.runout), 0.25 * spacing) << "the front crept";
  EXPECT_LT(std::abs(b.angle - a.angle), 0.5) << "the slope crept";
  EXPECT_LT(b.max_speed, 0.01 * scale) << "the deposit is not at rest";
}

void collapse(double spacing, double rest_seconds) {
  auto run = validation::load(examples + "granular_collapse.yaml", spacing);
  auto& sim = *run->sim;
  sim.setup();
  const int column = validation::set_index(sim, "column");
  const double L0 = 0.1, H0 = 0.2;
  sim.advance_to(1.5);
  const Deposit a = deposit(sim, column, spacing);
  const double runout = (a.runout - L0) / L0, scale = std::sqrt(9.81 * H0);
  std::printf("granular collapse a = 2: d = %g m (%.0f across H0), %lld steps, L_inf %.4f m, normalised runout "
              "(L_inf - L0)/L0 = %.3f (band 2.4-3.6), final height %.4f m (H/H0 %.3f), surface slope %.1f deg; at "
              "1.5 s the 99th-percentile speed %.2e m/s (%.2f %% of sqrt(g H0)), the largest %.2e m/s (%.2f %%)\n",
              spacing, H0 / spacing, static_cast<long long>(sim.steps()), a.runout, runout, a.height, a.height / H0,
              a.angle, a.speed_99, 100.0 * a.speed_99 / scale, a.max_speed, 100.0 * a.max_speed / scale);
  EXPECT_GE(runout, 2.4);
  EXPECT_LE(runout, 3.6);
  EXPECT_LT(a.max_speed, 0.01 * scale) << "the deposit is not at rest at 1.5 s";
  check_rest(sim, column, spacing, a, rest_seconds);
}

}  // namespace

// Coarse: 25 particles across H0 (d = 8 mm), and the deposit for 2 s more (sand 1.0.0's stress update crept here:
// the slope lost 0.9 degrees in those 2 s; with 1.1.0's walls a corner grain still orbited at 3 % of sqrt(g H0)).
TEST(GranularCollapse, RunoutInTheBandAndTheDepositIsAtRestAndKeepsItsSlope) { collapse(0.008, 2.0); }

// Fine: 50 across H0 (d = 4 mm, as the methods brief asks for), and the deposit followed for 10 s more.
TEST(GranularCollapseFine, RunoutInTheBandAndTheDepositAfterTenSecondsFine) {
  if (!fine()) GTEST_SKIP() << "set USPH_FINE=1 (ctest -L validation_fine)";
  collapse(0.004, 10.0);
}

// Sand fading to water by weight (0.6-0.8 s, after the deposit has formed): before, the deposit's front has stopped
// (it moves under 2 cm from 0.5 to 0.6 s); during the fade the grains' speeds grow smoothly (the largest stays under
// sqrt(2 g H0), the free-fall speed from the column's height: no jump); after, the liquid runs out beyond the sand's
// runout by at least half of it.
TEST(SandToWater, FadingTheSandWeightTurnsTheDepositIntoAFlowingLiquid) {
  auto run = validation::load(std::string(USPH_SOURCE_DIR) + "/tests/validation/scenes/sand_to_water.yaml", 0.008);
  auto& sim = *run->sim;
  sim.setup();
  const int column = validation::set_index(sim, "column");
  sim.advance_to(0.5);
  const double front_05 = deposit(sim, column, 0.008).runout;
  sim.advance_to(0.6);
  const double front_06 = deposit(sim, column, 0.008).runout;
  double fastest = 0.0;
  for (int k = 1; k <= 40; ++k) {
    sim.advance_to(0.6 + 0.005 * k);
    fastest = std::max(fastest, deposit(sim, column, 0.008).max_speed);
  }
  sim.advance_to(1.5);
  const double front_15 = deposit(sim, column, 0.008).runout;
  std::printf("sand to water: front %.4f m at 0.5 s, %.4f m at 0.6 s (sand), largest speed during the fade %.3f m/s "
              "(free fall from H0 %.3f), front %.4f m at 1.5 s (liquid)\n", front_05, front_06, fastest,
              std::sqrt(2 * 9.81 * 0.2), front_15);
  EXPECT_LT(front_06 - front_05, 0.02);
  EXPECT_LT(fastest, std::sqrt(2 * 9.81 * 0.2));
  EXPECT_GT(front_15 - 0.1, 1.5 * (front_06 - 0.1));
}
