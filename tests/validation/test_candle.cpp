// The melting candle (examples/scenes/candle.yaml; Lenaerts & Dutre 2009, Fig. 6): every frame, each wax particle
// above the melting range is fluid (elastic weight 0, no bonds) and each one below it elastic; mass is conserved
// exactly (every particle's, bit for bit); part of the wax melts; in the fine run (2 mm, 6 s) some of it solidifies
// again and keeps its shape once cold.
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

double distance(const usph::core::Simulation& sim, int64_t a, int64_t b) {
  const auto& ps = sim.particles();
  const int32_t i = validation::index_of(sim, a), j = validation::index_of(sim, b);
  return std::hypot(ps.x(0)[i] - ps.x(0)[j], ps.x(1)[i] - ps.x(1)[j]);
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
      out.push_back({ps.ids()[i], ps.ids()[j], std::hypot(ps.x(0)[i] - ps.x(0)[j], ps.x(1)[i] - ps.x(1)[j])});
    }
  }
  return out;
}

}  // namespace

TEST(Candle, WaxIsFluidAboveAndElasticBelowTheMeltingRangeEveryFrame) {
  const double spacing = std::getenv("USPH_FINE") ? 0.002 : 0.004, end = std::getenv("USPH_FINE") ? 6.0 : 2.0;
  auto run = validation::load(std::string(USPH_SOURCE_DIR) + "/examples/scenes/candle.yaml", spacing);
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
  double share = 0.0;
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
    }
    share = fluid_sum / count;
  }
  // Particles that were fully fluid once and are solid (elastic weight 1, bonded) at the end: re-solidified drips.
  const auto& ps = sim.particles();
  const int32_t* state = ps.channel(*ps.find("elastic_state")).ints();
  int resolidified = 0;
  double speed = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i)
    if (ps.sets()[i] == wax && melted.count(ps.ids()[i]) && sim.weight_of(elastic, i) == 1.0 && state[i] != 0) {
      ++resolidified;
      speed = std::max(speed, std::hypot(ps.v(0)[i], ps.v(1)[i]));
    }
  std::printf("candle: d = %g m, %lld steps to %g s, %d frames, %d particle checks, %d violations; melted share at "
              "the end %.3f, %zu particles melted at some frame, %d of them solid again (fastest %.3f m/s); mass "
              "%.12g -> %.12g\n",
              spacing, static_cast<long long>(sim.steps()), sim.time(), frames, checked, violations, share,
              melted.size(), resolidified, speed, total(m0), total(masses(sim)));
  // Shape once cold: how much the bonds of wax that had solidified again a second before the end changed since.
  double worst_change = 0.0;
  for (const Bond& b : cold) {
    const double now = distance(sim, b.a, b.b);
    worst_change = std::max(worst_change, std::abs(now - b.length));
  }
  std::printf("candle: %zu bonds of re-solidified wax followed over the last second: largest length change %.3g d\n",
              cold.size(), worst_change / spacing);
  if (std::getenv("USPH_FINE")) {
    EXPECT_GT(resolidified, 0) << "by 6 s some molten wax has solidified again";
    EXPECT_FALSE(cold.empty());
    EXPECT_LT(worst_change, 0.1 * spacing) << "a re-solidified drip keeps its shape once cold";
  }
  EXPECT_EQ(violations, 0);
  EXPECT_GT(checked, 0);
  EXPECT_EQ(masses(sim), m0) << "every particle keeps its mass exactly";
  EXPECT_GT(share, 0.01) << "the flame melts some wax";
  EXPECT_LT(share, 0.9) << "most of the candle stays solid";
}
