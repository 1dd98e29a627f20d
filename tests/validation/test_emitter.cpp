// Emitters (core/src/simulation_emit.cpp): the count follows rate x time within one particle per step, layers come
// every d / |v|, no new particle is closer than 0.5 d to another when it appears, global ids stay unique, and the
// plugins initialise what setup would have (ABI 1.4 particles_added: the fluid's volume, heat's temperature).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "elastic_measures.hpp"
#include "scene_runner.hpp"

namespace {

const std::string scenes = std::string(USPH_SOURCE_DIR) + "/tests/validation/scenes/";

// The smallest distance from particle i to any other.
double nearest(const usph::core::Simulation& sim, int32_t i) {
  const auto& ps = sim.particles();
  double best = 1e300;
  for (int32_t j = 0; j < ps.size(); ++j) {
    if (j == i) continue;
    double r2 = 0.0;
    for (int a = 0; a < 3; ++a) r2 += (ps.x(a)[i] - ps.x(a)[j]) * (ps.x(a)[i] - ps.x(a)[j]);
    best = std::min(best, r2);
  }
  return std::sqrt(best);
}

// Watches every step: particles whose global id is new since the last step are the emitted ones; their distance to
// every other particle is measured right after the step they appeared in (they moved |v| dt << d since).
struct Watch {
  int64_t seen = 0;
  double closest = 1e300;
  int64_t checked = 0;
  double largest_dt = 0.0;
  void after_step(const usph::core::Simulation& sim) {
    const auto& ps = sim.particles();
    int64_t top = seen;
    for (int32_t i = 0; i < ps.size(); ++i)
      if (ps.ids()[i] >= seen) {
        closest = std::min(closest, nearest(sim, i));
        ++checked;
        top = std::max(top, ps.ids()[i] + 1);
      }
    seen = top;
    largest_dt = std::max(largest_dt, sim.last_dt());
  }
};

}  // namespace

// Rate mode: after every 10 ms, count = floor(rate (t - start)) less at most what one step owes (rate x dt + 1); new
// particles at least 0.5 d from every other; they carry the fluid's volume m / rho0 and heat's 330 K.
TEST(Emitter, CountFollowsRateTimesTime) {
  auto run = validation::load(scenes + "emitter_rate.yaml", 0.02);
  auto& sim = *run->sim;
  sim.setup();
  const int jet = validation::set_index(sim, "jet");
  const double rate = 200.0, start = 0.1, end = 0.6, d = 0.02;
  Watch watch;
  watch.seen = sim.particles().size();
  sim.set_step_observer([&] { watch.after_step(sim); });
  double worst_short = 0.0;
  for (int k = 1; k * 0.01 <= 0.8 + 1e-12; ++k) {
    sim.advance_to(k * 0.01);
    const double due = rate * std::max(0.0, std::min(sim.time(), end) - start);
    const double count = double(sim.sets()[size_t(jet)].count);
    EXPECT_LE(count, due + 1e-9) << "at t = " << sim.time();
    EXPECT_GE(count, due - rate * watch.largest_dt - 1.0) << "at t = " << sim.time();
    worst_short = std::max(worst_short, due - count);
  }
  const auto& ps = sim.particles();
  std::set<int64_t> ids(ps.ids(), ps.ids() + ps.size());
  const double* T = validation::real_channel(sim, "temperature");
  const double* V = validation::real_channel(sim, "fluid_volume");
  const double* m = ps.channel(ps.mass).reals();
  double worst_T = 0.0, worst_V = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i) {
    if (ps.sets()[i] != jet) continue;
    worst_T = std::max(worst_T, std::abs(T[i] - 330.0));
    worst_V = std::max(worst_V, std::abs(V[i] - m[i] / 1000.0) / (d * d));
  }
  std::printf("emitter, rate 200/s for 0.5 s: %d emitted (100 due), %lld steps, largest dt %.3g s, largest shortfall "
              "%.2f particles, %lld new particles checked, nearest neighbour at emission %.3f d; temperature off by "
              "%.1e K, volume off by %.1e d^2\n",
              sim.sets()[size_t(jet)].count, static_cast<long long>(sim.steps()), watch.largest_dt, worst_short,
              static_cast<long long>(watch.checked), watch.closest / d, worst_T, worst_V);
  EXPECT_EQ(sim.sets()[size_t(jet)].count, 100);
  EXPECT_EQ(int64_t(ids.size()), int64_t(ps.size())) << "global ids repeat";
  EXPECT_EQ(watch.checked, 100);
  EXPECT_GE(watch.closest, 0.5 * d);
  EXPECT_LT(worst_T, 1e-9);
  EXPECT_LT(worst_V, 1e-12);
}

// Layer mode (3D): a layer of the 25 sites every d / |v|: 30 layers in 0.4 s at 1.5 m/s, within one layer.
TEST(Emitter, LayersEveryDOverV) {
  auto run = validation::load(scenes + "emitter_layers.yaml", 0.02);
  auto& sim = *run->sim;
  sim.setup();
  const int jet = validation::set_index(sim, "jet");
  Watch watch;
  watch.seen = sim.particles().size();
  sim.set_step_observer([&] { watch.after_step(sim); });
  sim.advance_to(0.2);
  const int32_t half = sim.sets()[size_t(jet)].count;
  sim.advance_to(0.5);
  const int32_t all = sim.sets()[size_t(jet)].count;
  std::printf("emitter, layers of 25 at 1.5 m/s: %d by 0.2 s (15 layers: 375), %d by 0.5 s (30 layers: 750), %lld "
              "steps, nearest neighbour at emission %.3f d\n",
              half, all, static_cast<long long>(sim.steps()), watch.closest / 0.02);
  EXPECT_NEAR(half, 375, 25);
  EXPECT_NEAR(all, 750, 25);
  EXPECT_EQ(all % 25, 0) << "a layer was placed in part";
  EXPECT_GE(watch.closest, 0.5 * 0.02);
}
