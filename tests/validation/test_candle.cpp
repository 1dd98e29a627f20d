// The melting candle (examples/scenes/candle.yaml; Lenaerts & Dutre 2009, Fig. 6): every frame, each wax particle
// above the melting range is fluid (elastic weight 0, no bonds) and each one below it elastic; mass is conserved
// exactly (every particle's, bit for bit); part of the wax melts; in the fine runs (2D at 2 mm, and
// examples/scenes/candle3d.yaml at 4 mm, each for 6 s) some of it solidifies again and keeps its shape once cold.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "elastic_measures.hpp"
#include "scene_runner.hpp"

namespace {

int call_of(const usph::core::Simulation& sim, const std::string& id) {
  for (int b = 0; b < sim.behavior_count(); ++b)
    if (id == sim.behavior_id(b)) return b;
  return -1;
}

// Every particle's mass by global id (the host re-sorts particles, so a plain sum changes in its last bits).
std::vector<double> masses(const usph::core::Simulation& sim) {
  const auto& ps = sim.particles();
  const double* m = ps.channel(ps.mass).reals();
  std::vector<double> out(size_t(ps.size()));
  for (int32_t i = 0; i < ps.size(); ++i) out[size_t(ps.ids()[i])] = m[i];
  return out;
}
double total(const std::vector<double>& m) {
  double s = 0.0;
  for (double x : m) s += x;
  return s;
}

struct Bond {
  int64_t a, b;
  double length;
};

double separation(const usph::core::Simulation& sim, int32_t i, int32_t j) {
  const auto& ps = sim.particles();
  return std::hypot(ps.x(0)[i] - ps.x(0)[j], ps.x(1)[i] - ps.x(1)[j], ps.x(2)[i] - ps.x(2)[j]);
}

double distance(const usph::core::Simulation& sim, int64_t a, int64_t b) {
  return separation(sim, validation::index_of(sim, a), validation::index_of(sim, b));
}

double speed(const usph::core::Simulation& sim, int32_t i) {
  const auto& ps = sim.particles();
  return std::hypot(ps.v(0)[i], ps.v(1)[i], ps.v(2)[i]);
}

// The bonds (by global ids, with their current lengths) of wax particles that were fully fluid once and are fully
// solid now.
std::vector<Bond> resolidified_bonds(const usph::core::Simulation& sim, int wax, int elastic,
                                     const std::set<int64_t>& melted) {
  const auto& ps = sim.particles();
  const auto& ch = ps.channel(*ps.find("elastic_bonds"));
  const int32_t* state = ps.channel(*ps.find("elastic_state")).ints();
  std::vector<Bond> out;
  for (int32_t i = 0; i < ps.size(); ++i) {
    if (ps.sets()[i] != wax || !melted.count(ps.ids()[i]) || state[i] != 1 || sim.weight_of(elastic, i) != 1.0) continue;
    for (int32_t e = ch.offsets()[size_t(i)]; e < ch.offsets()[size_t(i) + 1]; ++e) {
      const int32_t j = ch.ints()[e];
      out.push_back({ps.ids()[i], ps.ids()[j], separation(sim, i, j)});
    }
  }
  return out;
}

// Runs a candle scene to `end` at `spacing`, checking every frame, and asserts what holds for every candle; `fine`
// adds the re-solidification checks of a run long enough for drips to cool.
void run_candle(const std::string& scene, double spacing, double end, bool fine) {
  auto run = validation::load(std::string(USPH_SOURCE_DIR) + "/examples/scenes/" + scene, spacing);
  auto& sim = *run->sim;
  sim.setup();
  const int elastic = call_of(sim, "elastic"), fluid = call_of(sim, "fluid");
  const int wax = validation::set_index(sim, "wax");
  ASSERT_GE(elastic, 0);
  ASSERT_GE(fluid, 0);
  const std::vector<double> m0 = masses(sim);
  const double t_solid = 328.15, t_liquid = 333.15;
  std::set<int64_t> melted;  // global ids of wax particles that have been fully fluid
  int checked = 0, violations = 0, frames = 0;
  double share = 0.0, late_speed = 0.0;  // the fastest wax particle over the last second
  std::vector<Bond> cold;  // bonds of re-solidified particles one second before the end
  for (int k = 1; k * 0.04 <= end + 1e-9; ++k) {
    sim.advance_to(k * 0.04);
    ++frames;
    if (std::abs(sim.time() - (end - 1.0)) < 0.02) cold = resolidified_bonds(sim, wax, elastic, melted);
    const auto& ps = sim.particles();
    const double* T = validation::real_channel(sim, "temperature");
    const double* rate = validation::real_channel(sim, "heat_rate");
    const int32_t* state = ps.channel(*ps.find("elastic_state")).ints();
    double fluid_sum = 0.0;
    int count = 0;
    for (int32_t i = 0; i < ps.size(); ++i) {
      if (ps.sets()[i] != wax) continue;
      ++count;
      // The weights of a step follow the temperature at its start; the end stage then moved T by rate * dt.
      const double margin = std::abs(rate[i]) * sim.last_dt() + 1e-9;
      const double we = sim.weight_of(elastic, i), wf = sim.weight_of(fluid, i);
      fluid_sum += wf;
      if (T[i] >= t_liquid + margin) {
        ++checked;
        if (we != 0.0 || wf != 1.0 || state[i] != 0) ++violations;
      } else if (T[i] <= t_solid - margin) {
        ++checked;
        if (we != 1.0 || wf != 0.0) ++violations;
      }
      if (wf == 1.0) melted.insert(ps.ids()[i]);
      if (sim.time() > end - 1.0 + 1e-9) late_speed = std::max(late_speed, speed(sim, i));
    }
    share = fluid_sum / count;
  }
  // Particles that were fully fluid once and are solid (elastic weight 1, bonded) at the end: re-solidified drips.
  const auto& ps = sim.particles();
  const int32_t* state = ps.channel(*ps.find("elastic_state")).ints();
  int resolidified = 0, degenerate = 0;
  double fastest = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i)
    if (ps.sets()[i] == wax && melted.count(ps.ids()[i]) && sim.weight_of(elastic, i) == 1.0 && state[i] != 0) {
      ++resolidified;
      degenerate += state[i] == 2;
      fastest = std::max(fastest, speed(sim, i));
    }
  std::printf("candle (%s): d = %g m, %lld steps to %g s, %d frames, %d particle checks, %d violations; melted share "
              "at the end %.3f, %zu particles melted at some frame, %d of them solid again (%d without stress of their "
              "own; fastest %.3f m/s); fastest wax particle over the last second %.3f m/s; mass %.12g -> %.12g\n",
              scene.c_str(), spacing, static_cast<long long>(sim.steps()), sim.time(), frames, checked, violations,
              share, melted.size(), resolidified, degenerate, fastest, late_speed, total(m0), total(masses(sim)));
  // Shape once cold: how much the bonds of wax that had solidified again a second before the end changed since.
  double worst_change = 0.0;
  for (const Bond& b : cold) {
    const double now = distance(sim, b.a, b.b);
    worst_change = std::max(worst_change, std::abs(now - b.length));
  }
  std::printf("candle: %zu bonds of re-solidified wax followed over the last second: largest length change %.3g d\n",
              cold.size(), worst_change / spacing);
  if (fine) {
    EXPECT_GT(resolidified, 0) << "by 6 s some molten wax has solidified again";
    EXPECT_FALSE(cold.empty());
    EXPECT_LT(worst_change, 0.1 * spacing) << "a re-solidified drip keeps its shape once cold";
    // Nothing falls or swings in the last second: free fall from the top lands at 1.4 m/s, a drip that hung on a
    // few bonds swung through the 3D body at 2.3 m/s before fusing.
    EXPECT_LT(late_speed, 1.0);
  }
  EXPECT_EQ(violations, 0);
  EXPECT_GT(checked, 0);
  EXPECT_EQ(masses(sim), m0) << "every particle keeps its mass exactly";
  EXPECT_GT(share, 0.01) << "the flame melts some wax";
  EXPECT_LT(share, 0.9) << "most of the candle stays solid";
}

}  // namespace

TEST(Candle, WaxIsFluidAboveAndElasticBelowTheMeltingRangeEveryFrame) {
  const bool fine = std::getenv("USPH_FINE") != nullptr;
  run_candle("candle.yaml", fine ? 0.002 : 0.004, fine ? 6.0 : 2.0, fine);
}

// The 3D candle at its own 4 mm for the 2D fine run's 6 s (about 25 minutes on two cores): fine label only.
TEST(Candle3dFine, WaxMeltsRunsDownAndSolidifiesAgain) {
  if (!std::getenv("USPH_FINE")) GTEST_SKIP() << "the 3D candle runs under USPH_FINE (label validation_fine)";
  run_candle("candle3d.yaml", 0.004, 6.0, true);
}
