// Plugin failures at run time: a throwing kernel and NaN accelerations, with the messages a user sees.
#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "plugin_loader.hpp"
#include "usph/core/simulation.hpp"

namespace {

namespace fs = std::filesystem;
using usph::core::Simulation;
using usph::core::SimulationError;
using usph::core::SimulationSettings;

std::string fixture(const std::string& name) { return (fs::path(USPH_FIXTURE_DIR) / name).string(); }

std::vector<std::array<double, 3>> lattice(int n, double d) {
  std::vector<std::array<double, 3>> out;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) out.push_back({i * d, j * d, k * d});
  return out;
}

// Runs `sim` to t and returns the SimulationError's message ("" when none was thrown).
std::string error_of(Simulation& sim, double t) {
  try {
    sim.advance_to(t);
  } catch (const SimulationError& e) {
    return e.what();
  }
  return "";
}

TEST(PluginFailure, ThrowingKernelStopsWithBehaviorFilePassAndExceptionText) {
  usph::host::PluginLoader loader;
  const std::string f = fixture("abi_fx_throws.so");
  ASSERT_TRUE(loader.load(f).ok());
  Simulation sim(SimulationSettings{});
  const int set = sim.add_set("water", false);
  const int call = sim.add_behavior(&loader.find("abi_throw")->desc, f);
  sim.use(set, sim.add_instance("thrower", call, {}));
  sim.add_particles(set, lattice(4, 0.01));
  sim.setup();
  const std::string what = error_of(sim, 0.1);
  EXPECT_NE(what.find("behavior 'abi_throw' (" + f + ") failed in explode (stage forces) at t = 0 s: "),
            std::string::npos)
      << what;
  EXPECT_NE(what.find("exception: boom"), std::string::npos) << what;
  EXPECT_EQ(sim.steps(), 0);
}

// A pair kernel that adds to its neighbors (a scatter): its chunks race in parallel, unseen by the host (the
// ThreadSanitizer build of CI runs this test on its own and expects TSan's report of that race in scatter.cpp)...
std::string run_scatter(bool check_writes, int64_t* steps = nullptr, int side = 8, double until = 0.01) {
  usph::host::PluginLoader loader;
  const std::string f = fixture("abi_fx_scatter.so");
  EXPECT_TRUE(loader.load(f).ok());
  SimulationSettings s;
  s.check_writes = check_writes;
  Simulation sim(s);
  const int set = sim.add_set("water", false);
  const int call = sim.add_behavior(&loader.find("abi_scatter")->desc, f);
  sim.use(set, sim.add_instance("scatterer", call, {}));
  sim.add_particles(set, lattice(side, 0.01));
  sim.setup();
  const std::string what = error_of(sim, until);
  if (steps) *steps = sim.steps();
  return what;
}

// TSan sees the race only in a step where two threads run neighboring chunks at once (a stolen task is ordered
// after its spawn): four threads whatever the machine has, 16 chunks of 256, many steps (two chunks over a few
// steps once went unreported in CI).
TEST(PluginFailure, ScatteringKernelRunsUnseenWithoutTheWriteCheck) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 4);
  tbb::task_arena arena(4);
  int64_t steps = -1;
  std::string what;
  arena.execute([&] { what = run_scatter(false, &steps, 16, 0.2); });
  EXPECT_EQ(what, "");
  EXPECT_GE(steps, 20);
}

// ...and the write check (check_writes) stops it at the first particle it changes outside its chunk.
TEST(PluginFailure, ScatteringKernelIsStoppedByTheWriteCheckNamingParticleAndChannel) {
  int64_t steps = -1;
  const std::string what = run_scatter(true, &steps);
  const std::string f = fixture("abi_fx_scatter.so");
  std::smatch m;
  ASSERT_TRUE(std::regex_match(what, m, std::regex(
      "behavior 'abi_scatter' \\(" + f + "\\) pass 'scatter' \\(stage forces\\) wrote particle (\\d+) \\(global id \\d+\\), "
      "outside its range \\[0, 256\\), in channel acceleration y: a kernel writes only the particles of its range "
      "\\(gather, never scatter; abi.h, pair passes 5\\), or its chunks race when they run in parallel")))
      << what;
  EXPECT_GE(std::stoi(m[1].str()), 256);
  EXPECT_EQ(steps, 0);
}

class NanFixture : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(loader.load(file).ok()); }
  void build(double nan_time, bool persistent, bool in_integrate = false, bool check_passes = false,
             double unstable_above_dt = 0.0, double max_rejected_share = 0.25) {
    SimulationSettings s;
    s.check_passes = check_passes;
    s.max_dt = 1e-3;
    s.max_rejected_share = max_rejected_share;
    sim = std::make_unique<Simulation>(s);
    set = sim->add_set("nan_blob", false);
    const int call = sim->add_behavior(&loader.find("abi_nan")->desc, file);
    sim->use(set, sim->add_instance("poison", call,
                                    {{nan_time, 0.0, 0.0}, {persistent ? 1.0 : 0.0, 0.0, 0.0}, {in_integrate ? 1.0 : 0.0, 0.0, 0.0},
                                     {unstable_above_dt, 0.0, 0.0}}));
    sim->add_particles(set, lattice(4, 0.01), {0.01, 0.0, 0.0});
    sim->setup();
  }
  const std::string file = fixture("abi_fx_nan.so");
  usph::host::PluginLoader loader;  // declared before sim: outlives it
  std::unique_ptr<Simulation> sim;
  int set = -1;
};

// NaN from a pass before integration on the retry too: the host stops after one rejection, naming the pass,
// instead of halving dt down to min_dt (19 times).
TEST_F(NanFixture, PersistentNanBeforeIntegrationStopsAtOnceNamingThePass) {
  build(0.05, true);
  const std::string what = error_of(*sim, 0.2);
  EXPECT_EQ(what.rfind("simulation stopped at t = ", 0), 0u) << what;
  EXPECT_NE(what.find("behavior 'abi_nan' (" + file + ") pass 'poison' (stage forces) wrote non-finite values into "
                      "acceleration x (64 in its range) again on the retry from the same state: the stages before "
                      "integration do not depend on the step size, so a smaller step cannot help"),
            std::string::npos)
      << what;
  EXPECT_NE(what.find("of set 'nan_blob'"), std::string::npos) << what;
  EXPECT_NE(what.find("active behaviors there: poison (abi_nan)"), std::string::npos) << what;
  EXPECT_EQ(sim->rejected_steps(), 1);
  EXPECT_GE(sim->time(), 0.05);
  EXPECT_LT(sim->time(), 0.2);
}

// With check_passes (usph run --check-passes) every attempt is checked: the first attempt names the pass, the
// retry confirms it, and the run stops after one rejection as well.
TEST_F(NanFixture, CheckPassesStopsAfterTheRetryConfirmsThePass) {
  build(0.05, true, false, true);
  const std::string what = error_of(*sim, 0.2);
  EXPECT_NE(what.find("pass 'poison' (stage forces) wrote non-finite values into acceleration x"), std::string::npos)
      << what;
  EXPECT_EQ(sim->rejected_steps(), 1);
}

// NaN written after the host's update depends on dt as far as the host knows: the step is halved until dt is
// 64 times smaller than when that pass first wrote it, then the run stops naming the pass.
TEST_F(NanFixture, PersistentNanInIntegrateStopsWhenDtIs64TimesSmaller) {
  build(0.05, true, true);
  const std::string what = error_of(*sim, 0.2);
  EXPECT_NE(what.find("behavior 'abi_nan' (" + file + ") pass 'poison_velocity' (stage integrate) still writes "
                      "non-finite values into velocity x at dt = "),
            std::string::npos)
      << what;
  EXPECT_NE(what.find(" times smaller than when it first did: halving the step further will not help"),
            std::string::npos)
      << what;
  // The unchecked first attempt, the checked one that names the pass, then halvings down to 1/64 of its dt.
  EXPECT_EQ(sim->rejected_steps(), 8);
}

// A step that fails whenever dt > 3e-4 s while max_dt lets it grow back to 1e-3 s each step: every accepted step
// (2.5e-4 s) costs two rejected attempts. After 64 attempts, 43 of them rejected, the run is called unstable.
TEST_F(NanFixture, ARunRejectingMostOfItsStepsStopsAsUnstable) {
  build(1e9, true, false, false, 3e-4);
  const std::string what = error_of(*sim, 1.0);
  EXPECT_NE(what.find("unstable: 43 of the last 64 attempted steps were rejected (the last: "), std::string::npos) << what;
  EXPECT_NE(what.find("the step the run's limits allow keeps failing (last accepted dt = 0.00024975 s), so lower cfl or "
                      "max_dt"),
            std::string::npos)
      << what;
  EXPECT_EQ(sim->rejected_steps(), 43);
  EXPECT_EQ(sim->steps(), 21);  // 21 + 43 = 64 attempts
}

// With max_rejected_share 1 the same run spirals to its end (the old behavior, for those who want it).
TEST_F(NanFixture, ARejectedShareOfOneNeverStopsARun) {
  build(1e9, true, false, false, 3e-4, 1.0);
  EXPECT_EQ(error_of(*sim, 0.05), "");
  EXPECT_EQ(sim->time(), 0.05);
  EXPECT_GT(sim->steps(), 64);
  EXPECT_GT(sim->rejected_steps(), sim->steps());  // most attempts rejected, and it still ran to the end
}

TEST_F(NanFixture, OneNanAttemptIsRejectedAndTheRetryRecovers) {
  build(0.05, false);
  EXPECT_EQ(error_of(*sim, 0.2), "");
  EXPECT_EQ(sim->time(), 0.2);
  EXPECT_GE(sim->rejected_steps(), 1);
  for (int32_t i = 0; i < sim->particles().size(); ++i)
    for (int a = 0; a < 3; ++a) ASSERT_TRUE(std::isfinite(sim->particles().x(a)[i])) << "particle " << i;
}

}  // namespace
