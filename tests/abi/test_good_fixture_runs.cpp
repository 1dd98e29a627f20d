// The good fixture in a core::Simulation: ragged particle-index channels survive every Morton re-sort, and
// per-cluster passes see exactly their set's particles.
#include <array>
#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "plugin_loader.hpp"
#include "usph/core/simulation.hpp"

namespace {

namespace fs = std::filesystem;
using usph::core::Channel;
using usph::core::Simulation;
using usph::core::SimulationSettings;

const std::string good_file = (fs::path(USPH_FIXTURE_DIR) / "abi_fx_good.so").string();

// A cube of n^3 lattice particles at `origin`, each added alone so that it gets its own random velocity.
void add_blob(Simulation& sim, int set, std::array<double, 3> origin, int n, double d, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> speed(-0.4, 0.4);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        sim.add_particles(set, {{origin[0] + i * d, origin[1] + j * d, origin[2] + k * d}},
                          {speed(rng), speed(rng), speed(rng)});
}

const Channel& channel(const Simulation& sim, const std::string& name) {
  const auto id = sim.particles().find(name);
  EXPECT_TRUE(id.has_value()) << name;
  return sim.particles().channel(*id);
}

class GoodFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto r = loader.load(good_file);
    ASSERT_TRUE(r.ok()) << r.message;
    desc = &loader.find("abi_good")->desc;
  }
  usph::host::PluginLoader loader;  // declared first: outlives every Simulation below
  const usph_behavior_desc* desc = nullptr;
};

TEST_F(GoodFixture, RaggedParticleIndicesFollowEveryMortonSort) {
  SimulationSettings s;
  s.spacing = 0.01;
  Simulation sim(s);
  std::vector<std::string> errors;
  sim.set_log([&](int level, const std::string& m) {
    if (level >= USPH_LOG_ERROR) errors.push_back(m);
  });
  const int a = sim.add_set("blob_a", false);
  const int b = sim.add_set("blob_b", false);
  const int call = sim.add_behavior(desc, good_file);
  const int inst = sim.add_instance("ring", call, {});
  sim.use(a, inst);
  sim.use(b, inst);
  std::mt19937_64 rng(12345);
  add_blob(sim, a, {0.0, 0.0, 0.0}, 7, s.spacing, rng);
  add_blob(sim, b, {0.1, 0.0, 0.0}, 6, s.spacing, rng);
  const int32_t n = 7 * 7 * 7 + 6 * 6 * 6;
  sim.setup();
  ASSERT_EQ(sim.particles().size(), n);
  const std::vector<int64_t> ids_after_setup(sim.particles().ids(), sim.particles().ids() + n);

  sim.advance_to(0.25);
  EXPECT_TRUE(errors.empty()) << errors.front();
  EXPECT_GE(sim.steps(), 20);
  const int64_t* ids = sim.particles().ids();
  // The particles really moved through the Morton order.
  EXPECT_NE(std::vector<int64_t>(ids, ids + n), ids_after_setup);
  EXPECT_NE(ids[0], ids_after_setup[0]);

  const Channel& ring = channel(sim, "abi_ring");
  const double* mismatches = channel(sim, "abi_ring_mismatches").reals();
  const double* checks = channel(sim, "abi_ring_checks").reals();
  const double* neighbors = channel(sim, "abi_neighbor_count").reals();
  // Every step's attempts, plus the initial state setup() computes for frame 0.
  const int64_t attempts = sim.steps() + sim.rejected_steps() + 1;
  double total_mismatches = 0.0, max_neighbors = 0.0;
  for (int32_t i = 0; i < n; ++i) {
    total_mismatches += mismatches[i];
    max_neighbors = std::max(max_neighbors, neighbors[i]);
    const int64_t k = ids[i] % 3 + 1;
    EXPECT_EQ(checks[i], double(attempts * k)) << "particle " << i;
    // The host's own copy agrees with what the plugin checked.
    ASSERT_EQ(ring.offsets()[size_t(i) + 1] - ring.offsets()[size_t(i)], k);
    for (int64_t e = 0; e < k; ++e) {
      const int32_t j = ring.ints()[ring.offsets()[size_t(i)] + e];
      ASSERT_GE(j, 0);
      ASSERT_LT(j, n);
      EXPECT_EQ(ids[j], (ids[i] + 1 + e) % n) << "particle " << i << " entry " << e;
    }
  }
  EXPECT_EQ(total_mismatches, 0.0);
  EXPECT_GT(max_neighbors, 0.0);  // the pair pass saw neighbor lists
}

TEST_F(GoodFixture, ClusterPassComputesEachSetsCentreOfMassAndTotalMass) {
  SimulationSettings s;
  s.spacing = 0.01;
  Simulation sim(s);
  const int a = sim.add_set("heavy", false, 2500.0);
  const int b = sim.add_set("light", false, 800.0);
  const int c = sim.add_set("bystander", false);  // does not carry the behavior: in no cluster
  const int call = sim.add_behavior(desc, good_file);
  const int inst = sim.add_instance("clusters", call, {});
  sim.use(a, inst);
  sim.use(b, inst);
  std::mt19937_64 rng(777);
  add_blob(sim, a, {0.0, 0.0, 0.0}, 6, s.spacing, rng);
  add_blob(sim, b, {0.0, 0.1, 0.0}, 5, s.spacing, rng);
  add_blob(sim, c, {0.1, 0.1, 0.0}, 3, s.spacing, rng);
  sim.setup();
  sim.advance_to(0.1);

  const int32_t n = sim.particles().size();
  const int32_t* set_of = sim.particles().sets();
  const double* mass = sim.particles().channel(sim.particles().mass).reals();
  const Channel& com = channel(sim, "abi_cluster_com");
  const double* cluster_mass = channel(sim, "abi_cluster_mass").reals();
  for (int set : {a, b}) {
    // Direct computation from the final state, in particle order like the cluster's member list.
    double m = 0.0, mx[3] = {0.0, 0.0, 0.0};
    int count = 0;
    for (int32_t i = 0; i < n; ++i)
      if (set_of[i] == set) {
        m += mass[i];
        for (int ax = 0; ax < 3; ++ax) mx[ax] += mass[i] * sim.particles().x(ax)[i];
        ++count;
      }
    const double volume = s.spacing * s.spacing * s.spacing;
    EXPECT_NEAR(m, count * sim.sets()[size_t(set)].material_density * volume, 1e-12 * m);
    for (int32_t i = 0; i < n; ++i) {
      if (set_of[i] != set) continue;
      EXPECT_EQ(cluster_mass[i], m) << "set " << set << " particle " << i;
      for (int ax = 0; ax < 3; ++ax) EXPECT_NEAR(com.reals(uint32_t(ax))[i], mx[ax] / m, 1e-12);
    }
  }
  for (int32_t i = 0; i < n; ++i) {
    if (set_of[i] != c) continue;
    EXPECT_EQ(cluster_mass[i], 0.0) << "bystander particle " << i << " was in a cluster";
  }
}

}  // namespace

// ABI 1.7: a channel on request exists only when an instance asks for it, or when another behavior declares it
// plainly; unasked, the pass sees a NULL view and the store has no such channel.
namespace {

const std::string on_request_file = (fs::path(USPH_FIXTURE_DIR) / "abi_fx_on_request.so").string();

struct PluginLoaderHolder {
  usph::host::PluginLoader loader;
  explicit PluginLoaderHolder(const std::string& file) {
    const auto r = loader.load(file);
    if (!r.ok()) throw std::runtime_error(r.message);
  }
};

struct OnRequestRun {
  bool allocated = false;
  std::vector<double> counts, seen;
  int64_t steps = 0;
};

OnRequestRun run_on_request(PluginLoaderHolder& h, double wants, bool with_sharer) {
  SimulationSettings s;
  s.spacing = 0.01;
  s.dimensions = 2;
  Simulation sim(s);
  const int set = sim.add_set("blob", false);
  const int call = sim.add_behavior(&h.loader.find("abi_on_request")->desc, on_request_file);
  sim.use(set, sim.add_instance("asker", call, {{wants, 0.0, 0.0}}));
  if (with_sharer) {
    const int sharer = sim.add_behavior(&h.loader.find("abi_plain_sharer")->desc, on_request_file);
    sim.use(set, sim.add_instance("sharer", sharer, {{0.0, 0.0, 0.0}}));
  }
  for (int k = 0; k < 10; ++k) sim.add_particles(set, {{0.01 * k, 0.0, 0.0}}, {0.0, 0.0, 0.0});
  sim.setup();
  sim.advance_to(0.05);
  OnRequestRun r;
  // The forces stage runs once per attempt: setup()'s initial state computes the first step's forces, and each
  // step the next one's.
  r.steps = sim.steps() + sim.rejected_steps();
  const auto& ps = sim.particles();
  const auto id = ps.find("abi_requested");
  r.allocated = id.has_value();
  const double* seen = ps.channel(*ps.find("abi_requested_seen")).reals();
  r.seen.assign(seen, seen + ps.size());
  if (id) r.counts.assign(ps.channel(*id).reals(), ps.channel(*id).reals() + ps.size());
  return r;
}

}  // namespace

TEST(OnRequestChannel, IsAllocatedOnlyWhenTheInstanceAsksForIt) {
  PluginLoaderHolder h(on_request_file);
  const OnRequestRun asked = run_on_request(h, 1.0, false);
  ASSERT_TRUE(asked.allocated);
  ASSERT_GE(asked.steps, 2);
  for (size_t i = 0; i < asked.seen.size(); ++i) {
    EXPECT_EQ(asked.seen[i], 1.0) << i;
    EXPECT_EQ(asked.counts[i], double(asked.steps)) << i;
  }
  const OnRequestRun unasked = run_on_request(h, 0.0, false);
  EXPECT_FALSE(unasked.allocated);
  for (size_t i = 0; i < unasked.seen.size(); ++i) EXPECT_EQ(unasked.seen[i], -1.0) << i;
}

TEST(OnRequestChannel, DeclaredPlainlyByAnotherBehaviorIsSharedUnasked) {
  PluginLoaderHolder h(on_request_file);
  const OnRequestRun r = run_on_request(h, 0.0, true);
  ASSERT_TRUE(r.allocated);
  for (size_t i = 0; i < r.seen.size(); ++i) {
    EXPECT_EQ(r.seen[i], 1.0) << i;
    EXPECT_EQ(r.counts[i], double(r.steps)) << i;
  }
}
