// Conformance of the fluid plugin as loaded from its .so: symmetric pair forces conserve momentum (in a periodic
// shear box of two fluids with density ratio 2.5, where a one-sided pair term would show); results do not depend
// on the thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <string>

#include <unistd.h>

#include <tbb/global_control.h>

#include "../validation/scene_runner.hpp"

namespace {

// up and down: the two blocks' behavior entries (plain names, or {use: NAME, weight: ...}).
std::string shear_box(const std::string& fluid, const std::string& scene_keys, const std::string& up = "water",
                      const std::string& down = "heavy") {
  // One file per test and process: ctest runs these tests side by side, and a shared name was read half-written.
  const std::string path = testing::TempDir() + "shear_box_" +
                           testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                           std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << "scene: {dimensions: 2, end: 0.2, particle_spacing: 0.05, periodic: {x: [0, 1], y: [0, 1]}" +
                             scene_keys + "}\n"
                         "behaviors:\n"
                         "  water: {plugin: fluid, " + fluid + "}\n"
                         "  heavy: {plugin: fluid, rest_density: 2500, " + fluid + "}\n"
                         "sets:\n"
                         "  up: {shape: {box: {min: [0, 0], max: [0.5, 1]}}, velocity: [0.2, 0.5], behaviors: [" + up + "]}\n"
                         "  down: {shape: {box: {min: [0.5, 0], max: [1, 1]}}, velocity: [-0.2, -0.5], behaviors: [" + down + "]}\n";
  return path;
}

std::array<double, 3> momentum(const usph::core::Simulation& sim, double& scale) {
  const auto& ps = sim.particles();
  const double* m = ps.channel(ps.mass).reals();
  std::array<double, 3> p{0, 0, 0};
  scale = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i)
    for (int a = 0; a < 2; ++a) {
      p[size_t(a)] += m[i] * ps.v(a)[i];
      scale += m[i] * std::abs(ps.v(a)[i]);
    }
  return p;
}

}  // namespace

void check_momentum(const std::string& fluid, const std::string& scene_keys = "", const std::string& up = "water",
                    const std::string& down = "heavy", int64_t min_steps = 100, double end = 0.2) {
  auto run = validation::load(shear_box(fluid, scene_keys, up, down), 0.05);
  run->sim->setup();
  double scale0;
  const auto p0 = momentum(*run->sim, scale0);
  run->sim->advance_to(end);
  double scale1;
  const auto p1 = momentum(*run->sim, scale1);
  EXPECT_GT(run->sim->steps(), min_steps);
  for (int a = 0; a < 2; ++a) EXPECT_NEAR(p1[size_t(a)], p0[size_t(a)], 1e-12 * scale0) << "axis " << a << ": " << fluid;
  EXPECT_GT(scale1, 0.2 * scale0) << "the shear flow should still be moving";
}

TEST(FluidConformance, SymmetricPressureForceConservesMomentum) {
  check_momentum("viscosity: 0, artificial_viscosity: 0, speed_of_sound: 20, hydrostatic_start: false");
}

// Both viscosities are written in pair-symmetric form (Morris: m_j (nu_i/rho_j + nu_j/rho_i); artificial: mean
// of 1/rho and of alpha h c), so they conserve momentum too, also between fluids of different rest density.
TEST(FluidConformance, ViscousForcesConserveMomentum) {
  check_momentum("viscosity: 0.01, artificial_viscosity: 0.5, speed_of_sound: 20, hydrostatic_start: false");
}

// The pair loops are compiled per kernel and with or without XSPH: the other variants conserve momentum as well.
TEST(FluidConformance, WendlandKernelConservesMomentum) {
  check_momentum("viscosity: 0.01, artificial_viscosity: 0.5, speed_of_sound: 20, hydrostatic_start: false",
                 ", kernel: wendland_c2, support_factor: 3");
}

TEST(FluidConformance, XsphCorrectionConservesMomentum) {
  check_momentum("viscosity: 0.01, xsph: 0.05, speed_of_sound: 20, hydrostatic_start: false");
}

// The SDK's pair weight min(w_i, w_j) is symmetric, so blocks that carry the fluid only in part (and with different
// weights) still conserve momentum: a one-sided weight (w_i alone) would not, since F_ij w_i != F_ji w_j.
TEST(FluidConformance, PartialWeightsConserveMomentum) {
  check_momentum("viscosity: 0.01, artificial_viscosity: 0.5, xsph: 0.05, speed_of_sound: 20, hydrostatic_start: false",
                 "", "{use: water, weight: 0.3}", "{use: heavy, weight: 0.8}");
}

// The same with weights that change during the run (per-particle weight channel, re-evaluated every step).
TEST(FluidConformance, FadingWeightsConserveMomentum) {
  check_momentum("viscosity: 0.01, artificial_viscosity: 0.5, speed_of_sound: 20, hydrostatic_start: false", "",
                 "{use: water, weight: [[0, 1], [0.2, 0.2]]}", "{use: heavy, weight: [[0, 0.4], [0.2, 1]]}");
}

// Frame 0 is written after setup, which computes the initial state (lists, begin, density and state stages):
// its densities are those the first step's state pass works with, not the zeros of a fresh store.
TEST(InitialState, FrameZeroDensityEqualsTheFirstStatePass) {
  auto run = validation::load(std::string(USPH_SOURCE_DIR) + "/examples/scenes/dambreak2d.yaml", 0.05);
  run->sim->setup();
  auto by_id = [](const usph::core::Simulation& sim, usph::core::ChannelId k) {
    const auto& ps = sim.particles();
    std::map<int64_t, double> out;
    for (int32_t i = 0; i < ps.size(); ++i) out[ps.ids()[i]] = ps.channel(k).reals()[i];
    return out;
  };
  const auto& ps = run->sim->particles();
  const auto frame0 = by_id(*run->sim, ps.density);
  const auto pressure0 = by_id(*run->sim, ps.pressure);
  // One step: its density and state stages run on the same positions, before it integrates.
  run->sim->advance_to(1e-5);
  ASSERT_EQ(run->sim->steps(), 1);
  EXPECT_EQ(by_id(*run->sim, ps.density), frame0);
  EXPECT_EQ(by_id(*run->sim, ps.pressure), pressure0);
  // Summation densities of the column: about rho0 inside (hydrostatically compressed by up to 1 %), less at the
  // free surface, where the kernel is cut off (about 0.62 rho0 at a top corner).
  std::vector<double> column;
  for (int32_t i = 0; i < ps.size(); ++i)
    if (ps.sets()[i] == 0) column.push_back(frame0.at(ps.ids()[i]));
  ASSERT_EQ(column.size(), 800u);  // 1 m x 2 m at d = 0.05 m
  std::sort(column.begin(), column.end());
  EXPECT_GT(column.front(), 500.0);
  EXPECT_LT(column.back(), 1010.0);
  EXPECT_NEAR(column[column.size() / 2], 1000.0, 10.0) << "median";
}

// DFSPH's pressure acceleration -sum_j V_j (kappa_i + rho0_j/rho0_i kappa_j) grad W is pair-symmetric in the
// mass-weighted sense, also between fluids of different rest density, so its solves conserve momentum too.
TEST(FluidConformance, DfsphSolvesConserveMomentum) {
  check_momentum("viscosity: 0.01, pressure_solver: dfsph", "", "water", "heavy", 5);
}

// To 0.05 s (20 steps): with these weights alone the fluid gets 0.3 and 0.8 of the pressure its solves find, the
// density error grows, and from 0.07 s the step falls to 3e-4 s (0.2 s took 94 s under TSan). Momentum is what
// this test checks; the weighted solve's convergence is a known failure (fluid README, DFSPH).
TEST(FluidConformance, DfsphWithPartialWeightsConservesMomentum) {
  check_momentum("viscosity: 0.01, pressure_solver: dfsph", "", "{use: water, weight: 0.3}", "{use: heavy, weight: 0.8}",
                 5, 0.05);
}

// A fluid instance of weight 0 adds nothing: the dam break with a second, weightless DFSPH instance is the same run.
TEST(FluidConformance, DfsphInstanceOfWeightZeroChangesNothing) {
  auto final_state = [](bool extra) {
    auto run = validation::load(std::string(USPH_SOURCE_DIR) + "/examples/scenes/dambreak2d.yaml", 0.05,
                                [extra](usph::host::SceneSpec& s) {
                                  for (auto& b : s.behaviors)
                                    if (b.name == "water") b.node["pressure_solver"] = "dfsph";
                                  if (!extra) return;
                                  // A fresh spec: a copied one would share (and, assigned, overwrite) water's YAML node.
                                  usph::host::BehaviorSpec ghost;
                                  ghost.name = "ghost";
                                  ghost.plugin = "fluid";
                                  ghost.node = YAML::Load("{plugin: fluid, pressure_solver: dfsph, viscosity: 5}");
                                  s.behaviors.push_back(ghost);
                                  usph::host::BehaviorUse u;
                                  u.name = "ghost";
                                  u.weight = 0.0;
                                  s.sets[0].behaviors.push_back(u);
                                });
    run->sim->setup();
    run->sim->advance_to(0.2);
    std::map<int64_t, std::array<double, 4>> out;
    const auto& ps = run->sim->particles();
    for (int32_t i = 0; i < ps.size(); ++i) out[ps.ids()[i]] = {ps.x(0)[i], ps.x(1)[i], ps.v(0)[i], ps.v(1)[i]};
    return out;
  };
  EXPECT_EQ(final_state(false), final_state(true));
}

// ABI 1.7 channels on request: DFSPH's warm start (fluid_kappa) and pending reactions (fluid_reaction), 40 B a
// particle, exist only in a scene that runs DFSPH, and the XSPH correction (fluid_xsph_dv, 24 B) only where XSPH
// can be on: a constant nonzero xsph, or one that a track may raise from 0.
TEST(FluidChannels, EachExistsOnlyWhereTheFluidCanUseIt) {
  auto channels = [](const char* solver, const char* xsph) {
    auto run = validation::load(std::string(USPH_SOURCE_DIR) + "/examples/scenes/dambreak2d.yaml", 0.05,
                                [&](usph::host::SceneSpec& s) {
                                  for (auto& b : s.behaviors)
                                    if (b.name == "water") {
                                      b.node["pressure_solver"] = solver;
                                      if (xsph) b.node["xsph"] = YAML::Load(xsph);
                                    }
                                });
    run->sim->setup();
    run->sim->advance_to(0.01);
    const auto& ps = run->sim->particles();
    return std::array<bool, 4>{ps.find("fluid_volume").has_value(), ps.find("fluid_xsph_dv").has_value(),
                               ps.find("fluid_kappa").has_value(), ps.find("fluid_reaction").has_value()};
  };
  EXPECT_EQ(channels("wcsph", nullptr), (std::array<bool, 4>{true, false, false, false}));
  EXPECT_EQ(channels("dfsph", nullptr), (std::array<bool, 4>{true, false, true, true}));
  EXPECT_EQ(channels("wcsph", "0.3"), (std::array<bool, 4>{true, true, false, false}));
  EXPECT_EQ(channels("wcsph", "{track: [[0.5, 0], [1, 0.3]]}"), (std::array<bool, 4>{true, true, false, false}));
}

TEST(FluidConformance, SameResultWithOneAndTwoThreads) {
  auto final_state = [](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    auto run = validation::load(std::string(USPH_SOURCE_DIR) + "/examples/scenes/dambreak2d.yaml", 0.05);
    run->sim->setup();
    run->sim->advance_to(0.1);
    std::map<int64_t, std::array<double, 4>> out;
    const auto& ps = run->sim->particles();
    for (int32_t i = 0; i < ps.size(); ++i) out[ps.ids()[i]] = {ps.x(0)[i], ps.x(1)[i], ps.v(0)[i], ps.v(1)[i]};
    return out;
  };
  EXPECT_EQ(final_state(1), final_state(2));
}

// The gather-only contract (abi.h, pair passes 5), checked by the host's write check: every fluid kernel, WCSPH and
// DFSPH, changes only the particles of its own chunk. At d = 0.03 m the shear box has 1089 particles: five chunks.
TEST(FluidConformance, KernelsWriteOnlyTheirOwnRange) {
  for (const std::string fluid : {"viscosity: 1.0e-3", "viscosity: 1.0e-3, pressure_solver: dfsph"}) {
    auto run = validation::load(shear_box(fluid, ""), 0.03, [](usph::host::SceneSpec& s) { s.check_writes = true; });
    run->sim->setup();
    EXPECT_NO_THROW(run->sim->advance_to(0.05)) << fluid;
    EXPECT_GT(run->sim->steps(), 2) << fluid;
    EXPECT_GT(run->sim->particles().size(), 512) << "the scene must span more than two chunks";
  }
}
