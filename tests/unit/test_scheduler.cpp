// Scheduler: identical results with 1 and 2 threads and whatever the input order of particles; zero-weight
// behaviors are skipped; boundary particles have lists only for a behavior that asks (ABI 1.5 boundary_lists).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <random>

#include <tbb/global_control.h>

#include "toy_behaviors.hpp"
#include "usph/core/simulation.hpp"

using namespace usph::core;

namespace {

// Runs the blob and returns the final state keyed by initial position (robust to input order).
std::map<std::pair<long, long>, std::array<double, 4>> run_keyed(int threads, unsigned shuffle_seed) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
  SimulationSettings s;
  s.dimensions = 2;
  s.spacing = 0.05;
  s.max_dt = 2e-3;
  Simulation sim(s);
  const int set = sim.add_set("blob", false);
  const int acc = sim.add_behavior(&toy::accel, "toy");
  const int fl = sim.add_behavior(&toy::fluid, "toy");
  sim.use(set, sim.add_instance("gravity", acc, {{0, -9.81, 0}}));
  sim.use(set, sim.add_instance("water", fl, {{1000, 0, 0}, {2e4, 0, 0}}));
  std::vector<std::array<double, 3>> pts;
  for (int i = 0; i < 24; ++i)
    for (int j = 0; j < 24; ++j) pts.push_back({0.05 * i + 0.013 * (j % 3), 0.045 * j, 0});
  std::vector<size_t> order(pts.size());
  std::iota(order.begin(), order.end(), size_t(0));
  if (shuffle_seed) {
    std::mt19937 rng(shuffle_seed);
    std::shuffle(order.begin(), order.end(), rng);
  }
  // Global ids follow the add order, so adding one at a time in a shuffled order changes the input order.
  std::vector<std::pair<long, long>> key_of_gid;
  for (size_t k : order) {
    sim.add_particles(set, {pts[k]});
    key_of_gid.emplace_back(std::lround(pts[k][0] * 1e4), std::lround(pts[k][1] * 1e4));
  }
  sim.setup();
  sim.advance_to(0.15);
  std::map<std::pair<long, long>, std::array<double, 4>> out;
  const ParticleStore& ps = sim.particles();
  for (int32_t i = 0; i < ps.size(); ++i)
    out[key_of_gid[size_t(ps.ids()[i])]] = {ps.x(0)[i], ps.x(1)[i], ps.v(0)[i], ps.v(1)[i]};
  EXPECT_GT(sim.steps(), 50);
  return out;
}

}  // namespace

TEST(Scheduler, SameResultWithOneAndTwoThreads) {
  const auto one = run_keyed(1, 0);
  const auto two = run_keyed(2, 0);
  ASSERT_EQ(one.size(), two.size());
  for (const auto& [k, v] : one) EXPECT_EQ(v, two.at(k)) << "bitwise difference between 1 and 2 threads";
}

TEST(Scheduler, SameResultWhateverTheInputOrder) {
  // Input order changes the global ids; setup's canonical order by position makes the arithmetic identical.
  const auto a = run_keyed(2, 0);
  const auto b = run_keyed(2, 99);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [k, v] : a) EXPECT_EQ(v, b.at(k)) << "bitwise difference after shuffling the input";
}

TEST(Scheduler, ZeroWeightBehaviorIsSkippedAndChangesNothing) {
  auto run = [](bool with_zero) {
    SimulationSettings s;
    s.dimensions = 2;
    s.spacing = 0.05;
    Simulation sim(s);
    const int set = sim.add_set("blob", false);
    const int acc = sim.add_behavior(&toy::accel, "toy");
    sim.use(set, sim.add_instance("gravity", acc, {{0, -9.81, 0}}));
    if (with_zero) {
      const int fl = sim.add_behavior(&toy::fluid, "toy");
      sim.use(set, sim.add_instance("water", fl, {{1000, 0, 0}, {2e4, 0, 0}}), 0.0);
    }
    sim.add_particles(set, {{0, 0, 0}, {0.03, 0, 0}, {0.06, 0.01, 0}});
    sim.setup();
    sim.advance_to(0.2);
    if (with_zero) {
      EXPECT_NE(sim.describe_plan().find("skipped (zero weight everywhere): toy_fluid"), std::string::npos);
    }
    return std::vector<double>(sim.particles().x(1), sim.particles().x(1) + 3);
  };
  EXPECT_EQ(run(false), run(true));
}

namespace {

// ABI 1.5 boundary_lists: a pair pass that records the list of every boundary particle (store indices; slots sized
// before the run, one per particle, each written only by the chunk that owns it).
std::vector<std::vector<int32_t>> g_boundary_lists;

void record_boundary_lists(const usph_pass_context& c) {
  for (int32_t i = c.begin; i < c.end; ++i) {
    if (!c.set_is_boundary[c.set_index[i]]) continue;
    auto& out = g_boundary_lists[size_t(i)];
    out.clear();
    if (c.neighbor_offsets)
      for (int32_t n = c.neighbor_offsets[i]; n < c.neighbor_offsets[i + 1]; ++n) out.push_back(c.neighbors[n]);
  }
}

inline constexpr usph_pass_desc lister_passes[] = {
    usph::sdk::pass("record", USPH_PASS_PAIR, USPH_STAGE_FORCES, &usph::sdk::kernel<&record_boundary_lists>)};

constexpr usph_behavior_desc lister(bool boundary_lists) {
  usph_behavior_desc d = usph::sdk::behavior("toy_lister", "1", "records boundary lists", toy::fluid_props, lister_passes);
  d.boundary_lists = boundary_lists ? 1u : 0u;
  return d;
}
constexpr usph_behavior_desc lister_with = lister(true), lister_without = lister(false);

// Water over a two-row wall, and a set that carries nothing beside it; nothing moves (no forces).
std::unique_ptr<Simulation> run_lister(const usph_behavior_desc* d) {
  SimulationSettings s;
  s.dimensions = 2;
  s.spacing = 0.05;
  auto owned = std::make_unique<Simulation>(s);
  Simulation& sim = *owned;
  const int water = sim.add_set("water", false), other = sim.add_set("other", false), wall = sim.add_set("wall", true);
  sim.use(water, sim.add_instance("lister", sim.add_behavior(d, "toy"), {{1000, 0, 0}, {2e4, 0, 0}}));
  std::vector<std::array<double, 3>> w, o, b;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) w.push_back({0.05 * i + 0.0131 * (j % 2), 0.05 * j + 0.01, 0});
  for (int j = 0; j < 4; ++j) o.push_back({0.45, 0.05 * j, 0});
  for (int i = -4; i < 12; ++i)
    for (int r = 1; r <= 2; ++r) b.push_back({0.05 * i, -0.05 * r + 0.02, 0});
  sim.add_particles(water, w);
  sim.add_particles(other, o);
  sim.add_particles(wall, b);
  g_boundary_lists.assign(w.size() + o.size() + b.size(), {});
  sim.setup();
  sim.advance_to(0.01);
  return owned;
}

}  // namespace

// The ABI's promise (abi.h: a weight is 0 on boundaries, always) is the host's to keep: the core refuses a
// behavior on a boundary set, as the scene parser does, so a plugin may read a boundary's weight as 0.
TEST(Scheduler, RefusesABehaviorOnAStaticBoundarySet) {
  SimulationSettings s;
  s.dimensions = 2;
  s.spacing = 0.05;
  Simulation sim(s);
  const int wall = sim.add_set("wall", true);
  const int inst = sim.add_instance("lister", sim.add_behavior(&lister_with, "toy"), {{1000, 0, 0}, {2e4, 0, 0}});
  try {
    sim.use(wall, inst);
    FAIL() << "a behavior on a boundary set was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "set 'wall' is a static boundary and takes no behaviors");
  }
}

TEST(Scheduler, BoundaryListsHoldExactlyTheBehaviorsParticlesWithinTheSupport) {
  const auto owned = run_lister(&lister_with);
  const Simulation& sim = *owned;
  const ParticleStore& ps = sim.particles();
  const int water = 0;
  const double H = sim.support();
  int listed = 0;
  for (int32_t i = 0; i < ps.size(); ++i) {
    if (ps.sets()[i] != 2) continue;
    std::vector<int32_t> expected;
    for (int32_t j = 0; j < ps.size(); ++j)
      if (ps.sets()[j] == water && std::hypot(ps.x(0)[i] - ps.x(0)[j], ps.x(1)[i] - ps.x(1)[j]) < H) expected.push_back(j);
    std::vector<int32_t> got = g_boundary_lists[size_t(i)];
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, expected) << "wall particle at (" << ps.x(0)[i] << ", " << ps.x(1)[i] << ")";
    listed += int(got.size());
  }
  // Not vacuous: the wall's top row sees the water above it (36 pairs in this geometry), and the set 'other' stands
  // within H of the wall but carries no lister, so the equality above also checks that it is left out.
  EXPECT_GT(listed, 0);
}

TEST(Scheduler, BoundaryParticlesHaveEmptyListsWithoutBoundaryLists) {
  const auto owned = run_lister(&lister_without);
  const ParticleStore& ps = owned->particles();
  for (int32_t i = 0; i < ps.size(); ++i) {
    if (ps.sets()[i] != 2) continue;
    EXPECT_TRUE(g_boundary_lists[size_t(i)].empty());
  }
}
