// Heat conduction (plugins/heat, Cleary & Monaghan 1999): a sinusoidal mode decays at the analytic rate, two
// blocks of different materials conserve total heat, and fixed-temperature walls give the linear steady profile.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "scene_runner.hpp"

namespace {

const std::string scenes = std::string(USPH_SOURCE_DIR) + "/tests/validation/scenes/";

double* temperature(usph::core::Simulation& sim) {
  return sim.particles().channel(*sim.particles().find("temperature")).reals();
}

// Total heat sum m c T (J per metre of depth in 2D), with c of each particle's set.
double total_heat(usph::core::Simulation& sim, const std::vector<double>& c_of_set) {
  const auto& ps = sim.particles();
  const double* m = ps.channel(ps.mass).reals();
  const double* T = temperature(sim);
  double q = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i) q += m[i] * c_of_set[size_t(ps.sets()[i])] * T[i];
  return q;
}

}  // namespace

// T = 300 + 10 sin(k x) decays as exp(-alpha k^2 t): after one time constant the amplitude is 10/e within 2 %.
TEST(Heat, SineModeDecaysAtTheAnalyticRate) {
  auto run = validation::load(scenes + "heat_sine_mode.yaml", 0.001);
  auto& sim = *run->sim;
  sim.setup();
  const double L = 0.04, k = 2.0 * M_PI / L, alpha = 237.0 / (2700.0 * 900.0), A0 = 10.0;
  double* T = temperature(sim);
  const auto& ps = sim.particles();
  for (int32_t i = 0; i < ps.size(); ++i) T[i] = 300.0 + A0 * std::sin(k * ps.x(0)[i]);
  const double tau = 1.0 / (alpha * k * k);
  sim.advance_to(tau);
  T = temperature(sim);
  double mean = 0.0, proj = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i) mean += T[i] / ps.size();
  for (int32_t i = 0; i < ps.size(); ++i) proj += 2.0 * (T[i] - mean) * std::sin(k * ps.x(0)[i]) / ps.size();
  const double expected = A0 * std::exp(-sim.time() / tau);
  std::printf("sine mode: L/d = %.0f, t = %.4f s (%lld steps), amplitude %.5f K, analytic %.5f K, error %.3f %%\n",
              L / 0.001, sim.time(), static_cast<long long>(sim.steps()), proj, expected,
              100.0 * (proj - expected) / expected);
  EXPECT_NEAR(mean, 300.0, 1e-9);
  EXPECT_NEAR(proj, expected, 0.02 * expected);
}

// Wax at 330 K against water at 290 K, no other neighbors: sum m c T is constant to 1e-10 relative while heat
// flows (the water warms by more than 1 K at the interface).
TEST(Heat, TwoBlocksInContactConserveTotalHeat) {
  auto run = validation::load(scenes + "heat_two_blocks.yaml", 0.001);
  auto& sim = *run->sim;
  sim.setup();
  std::vector<double> c(sim.sets().size());
  c[size_t(validation::set_index(sim, "wax"))] = 2500.0;
  c[size_t(validation::set_index(sim, "water"))] = 4186.0;
  const double q0 = total_heat(sim, c);
  sim.advance_to(20.0);
  const double q1 = total_heat(sim, c);
  const auto& ps = sim.particles();
  const double* T = temperature(sim);
  double warmest_water = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i)
    if (ps.sets()[i] == validation::set_index(sim, "water")) warmest_water = std::max(warmest_water, T[i]);
  std::printf("two blocks: %lld steps, heat %.12e -> %.12e J/m (relative change %.2e), warmest water %.3f K\n",
              static_cast<long long>(sim.steps()), q0, q1, (q1 - q0) / q0, warmest_water);
  EXPECT_GT(warmest_water, 291.0);
  EXPECT_NEAR(q1, q0, 1e-10 * q0);
}

// Between pinned walls held at 400 K and 300 K the bar's steady profile is a straight line: every particle within
// 0.5 % of the temperature difference of the least-squares line, which falls by the whole difference (within the
// one-spacing uncertainty of where a particle wall's temperature applies).
TEST(Heat, FixedTemperatureWallsGiveTheLinearSteadyProfile) {
  auto run = validation::load(scenes + "heat_fixed_walls.yaml", 0.001);
  auto& sim = *run->sim;
  sim.setup();
  sim.advance_to(5.0);
  const auto& ps = sim.particles();
  const double* T = temperature(sim);
  const int bar = validation::set_index(sim, "bar");
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  for (int32_t i = 0; i < ps.size(); ++i) {
    if (ps.sets()[i] != bar) continue;
    const double x = ps.x(0)[i];
    sx += x, sy += T[i], sxx += x * x, sxy += x * T[i], n += 1;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx), icept = (sy - slope * sx) / n;
  double worst = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i)
    if (ps.sets()[i] == bar) worst = std::max(worst, std::abs(T[i] - (icept + slope * ps.x(0)[i])));
  const double drop = -slope * 0.02;
  std::printf("fixed walls: %lld steps, line T(0) = %.3f K, T(L) = %.3f K, worst deviation %.4f K\n",
              static_cast<long long>(sim.steps()), icept, icept + slope * 0.02, worst);
  EXPECT_LT(worst, 0.5);
  EXPECT_NEAR(drop, 100.0, 100.0 * 2.0 * 0.001 / 0.02);
}
