// Control particles (plugins/control): a blob of water steered into a square of control particles ends covering it
// and at rest; the coverage is 0 inside fluid and 1 out of its reach; control at weight 0 changes nothing; the
// galloping fox (Fig. 4) runs coarse to its end with the fluid following its skin.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "elastic_measures.hpp"
#include "scene_runner.hpp"
#include "skin_shape.hpp"

namespace {

const std::string scene = std::string(USPH_SOURCE_DIR) + "/tests/validation/scenes/control_steer_blob.yaml";
constexpr double d = 0.01;

// Distance from particle i to the nearest particle of set s.
double nearest_of_set(const usph::core::Simulation& sim, int32_t i, int s) {
  const auto& ps = sim.particles();
  double best = 1e300;
  for (int32_t j = 0; j < ps.size(); ++j)
    if (j != i && ps.sets()[j] == s) best = std::min(best, std::hypot(ps.x(0)[i] - ps.x(0)[j], ps.x(1)[i] - ps.x(1)[j]));
  return best;
}

}  // namespace

// At the start: a control particle deeper inside the blob than its reach (2 H) has coverage at most 0.05; with the
// square moved 0.5 m away, out of the water's reach, every control particle has coverage 1.
TEST(Control, CoverageIsZeroInsideAndOneOutOfReach) {
  auto run = validation::load(scene, d);
  auto& sim = *run->sim;
  sim.setup();
  const int target = validation::set_index(sim, "target");
  const double* a = validation::real_channel(sim, "control_coverage");
  const auto& ps = sim.particles();
  int filled = 0;
  double worst_filled = 0.0;
  for (int32_t j = 0; j < ps.size(); ++j)
    if (ps.sets()[j] == target && 0.1 - std::hypot(ps.x(0)[j] - 0.07, ps.x(1)[j]) > 5.0 * d)
      ++filled, worst_filled = std::max(worst_filled, a[j]);
  auto away = validation::load(scene, d, [](usph::host::SceneSpec& s) {
    for (auto& set : s.sets)
      if (set.name == "target") set.shape.min[0] += 0.5, set.shape.max[0] += 0.5;
  });
  away->sim->setup();
  const double* b = validation::real_channel(*away->sim, "control_coverage");
  const auto& qs = away->sim->particles();
  int empty = 0;
  double worst_empty = 1.0;
  for (int32_t j = 0; j < qs.size(); ++j)
    if (qs.sets()[j] == validation::set_index(*away->sim, "target")) ++empty, worst_empty = std::min(worst_empty, b[j]);
  std::printf("coverage at the start: %d control particles deep in the water, highest %.3f (<= 0.05); %d out of its "
              "reach, lowest %.3f (1)\n", filled, worst_filled, empty, worst_empty);
  ASSERT_GT(filled, 0);
  ASSERT_GT(empty, 0);
  EXPECT_LE(worst_filled, 0.05);
  EXPECT_EQ(worst_empty, 1.0);
}

// After 2 s: at least 90 % of the control particles have water within a spacing, at most 5 % of the water is more
// than a spacing from every control particle, and the water is at rest.
TEST(Control, SteersBlobIntoTarget) {
  auto run = validation::load(scene, d);
  auto& sim = *run->sim;
  sim.setup();
  sim.advance_to(2.0);
  const int blob = validation::set_index(sim, "blob"), target = validation::set_index(sim, "target");
  const auto& ps = sim.particles();
  int cps = 0, covered = 0, water = 0, outside = 0;
  double fastest = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i) {
    if (ps.sets()[i] == target) {
      ++cps;
      covered += nearest_of_set(sim, i, blob) < d ? 1 : 0;
    } else if (ps.sets()[i] == blob) {
      ++water;
      outside += nearest_of_set(sim, i, target) > d ? 1 : 0;
      fastest = std::max(fastest, std::hypot(ps.v(0)[i], ps.v(1)[i]));
    }
  }
  std::printf("steered blob after 2 s (%lld steps): %d of %d control particles covered (%.1f %%, >= 90), %d of %d "
              "water particles outside (%.1f %%, <= 5), fastest %.2e m/s\n",
              static_cast<long long>(sim.steps()), covered, cps, 100.0 * covered / cps, outside, water,
              100.0 * outside / water, fastest);
  EXPECT_GE(double(covered), 0.9 * cps);
  EXPECT_LE(double(outside), 0.05 * water);
  EXPECT_LT(fastest, 1e-2);
}

// Control at weight 0 everywhere is no control at all: the water's positions after 0.3 s are bit for bit those of
// the run whose control particles carry no behavior.
TEST(Control, WeightZeroIsNoControl) {
  auto final_positions = [](bool with_control) {
    auto run = validation::load(scene, d, [&](usph::host::SceneSpec& s) {
      for (auto& set : s.sets)
        if (set.name == "target") {
          if (with_control) set.behaviors[0].weight = 0.0;
          else set.behaviors.clear();
        }
    });
    run->sim->setup();
    run->sim->advance_to(0.3);
    const auto& ps = run->sim->particles();
    std::vector<double> x;
    for (int32_t i = 0; i < ps.size(); ++i) x.push_back(ps.x(0)[i]), x.push_back(ps.x(1)[i]);
    return x;
  };
  const auto off = final_positions(true), none = final_positions(false);
  ASSERT_EQ(off.size(), none.size());
  size_t differ = 0;
  for (size_t k = 0; k < off.size(); ++k) differ += off[k] != none[k] ? 1 : 0;
  std::printf("control at weight 0 against none: %zu of %zu coordinates differ\n", differ, off.size());
  EXPECT_EQ(differ, 0u);
}

// The paper's figure 4 (examples/scenes/galloping.yaml) at a coarse spacing, to its end: the control particles move
// with the fox's skin (inside the posed mesh or within half a spacing of its surface), the fluid stays with them
// through sand, water and honey (at least 90 % of it within one support of the skin at every checked time, the
// share skin_follow.csv reports), and nothing blows up (every speed under 10 m/s, the scene's fastest skin speed
// being about 4).
TEST(GallopingScene, FoxRunsCoarseToTheEndAndTheFluidFollows) {
  constexpr double coarse = 0.07;
  // The floor (5 cm thick) gets two layers at the coarse spacing.
  auto run = validation::load(std::string(USPH_SOURCE_DIR) + "/examples/scenes/galloping.yaml", coarse,
                              [](usph::host::SceneSpec& s) {
                                for (auto& set : s.sets)
                                  if (set.name == "floor") set.shape.min[1] = -2.0 * coarse;
                              });
  auto& sim = *run->sim;
  sim.setup();
  const usph::host::SetSpec* fox = nullptr;
  for (const auto& s : run->scene.sets)
    if (s.name == "fox") fox = &s;
  ASSERT_NE(fox, nullptr);
  const usph::host::SkinnedMotion skin(fox->shape, *fox->kinematic, 3);
  const int cps = validation::set_index(sim, "fox"), fluid = validation::set_index(sim, "substance");
  const auto& ps = sim.particles();
  const double H = sim.support();
  for (double t = 0.5; t <= run->scene.end + 1e-9; t += 0.5) {
    sim.advance_to(t);
    const auto tris = skin.triangles(t);
    int followers = 0, near = 0;
    double worst_cp = 0.0, fastest = 0.0;
    for (int32_t i = 0; i < ps.size(); ++i) {
      const usph::host::Point3 x{ps.x(0)[i], ps.x(1)[i], ps.x(2)[i]};
      fastest = std::max(fastest, std::hypot(ps.v(0)[i], ps.v(1)[i], ps.v(2)[i]));
      const bool inside = usph::host::winding_number(tris, x) > 0.5;
      const double off = inside ? 0.0 : usph::host::distance_to_triangles(tris, x);
      if (ps.sets()[i] == cps) worst_cp = std::max(worst_cp, off);
      if (ps.sets()[i] == fluid) ++followers, near += off <= H ? 1 : 0;
    }
    const double share = double(near) / followers;
    std::printf("t %.1f s: %d fluid particles, %.1f %% within H of the skin; control particles at most %.4f m outside; "
                "fastest %.2f m/s\n", t, followers, 100.0 * share, worst_cp, fastest);
    EXPECT_LE(worst_cp, 0.5 * coarse) << "t = " << t;
    EXPECT_GE(share, 0.9) << "t = " << t;
    EXPECT_LT(fastest, 10.0) << "t = " << t;
  }
  std::printf("%lld steps, %.2f ms per step\n", (long long)sim.steps(), 1e3 * sim.stepping_seconds() / double(sim.steps()));
}
