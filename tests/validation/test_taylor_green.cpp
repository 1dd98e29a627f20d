// Taylor-Green vortex (issue 9, section 3): the periodic 2D vortex at Re = 100, whose kinetic energy decays as
// exp(-16 pi^2 nu t / L^2) E0, with DFSPH and free_surface: false (both signs of the density error corrected).
// Reference: ../shared/refdata/taylor_green_2d_decay.csv (KE/KE0 of the exact solution at Re = 100, every 0.1 s).
// The criterion (within 5 % over the first time constant, 0.633 s) is TaylorGreenFine (label
// validation_fine) and fails today: the particles' lattice, stretched at the vortex's stagnation points, loses
// energy to disorder (fluid README, "DFSPH status"). The default test pins down what holds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scene_runner.hpp"

namespace {

const std::string scene = std::string(USPH_SOURCE_DIR) + "/tests/validation/scenes/taylor_green.yaml";
constexpr double nu = 0.01, time_constant = 1.0 / (16.0 * M_PI * M_PI * nu);  // L = 1 m

// (t, KE/KE0 at Re = 100) from the reference file: columns t, umax_Re100, KE_Re100, ...
std::vector<std::pair<double, double>> reference() {
  std::ifstream in(std::string(USPH_REFDATA_DIR) + "/taylor_green_2d_decay.csv");
  std::vector<std::pair<double, double>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || !std::isdigit(static_cast<unsigned char>(line[0]))) continue;
    std::stringstream ss(line);
    double t, umax, ke;
    char comma;
    if (ss >> t >> comma >> umax >> comma >> ke) rows.emplace_back(t, ke);
  }
  return rows;
}

struct Decay {
  std::vector<double> ke;  // KE/KE0 every 0.01 s from t = 0
  int64_t steps = 0;
  std::string summary;
  double at(double t) const { return ke[size_t(std::lround(t / 0.01))]; }
};

Decay run(double spacing, double end) {
  auto r = validation::load(scene, spacing, [&](usph::host::SceneSpec& s) { s.end = end; });
  usph::core::Simulation& sim = *r->sim;
  sim.setup();
  const auto& ps = sim.particles();
  auto energy = [&] {
    double ke = 0.0;
    const double* m = ps.channel(ps.mass).reals();
    for (int32_t i = 0; i < ps.size(); ++i) ke += 0.5 * m[i] * (ps.v(0)[i] * ps.v(0)[i] + ps.v(1)[i] * ps.v(1)[i]);
    return ke;
  };
  Decay d;
  const double e0 = energy();
  d.ke.push_back(1.0);
  for (int k = 1; k * 0.01 <= end + 1e-9; ++k) {
    sim.advance_to(k * 0.01);
    d.ke.push_back(energy() / e0);
  }
  d.steps = sim.steps();
  d.summary = sim.behavior_summaries();
  return d;
}

void report(const char* what, const Decay& d, size_t every) {
  std::printf("%s: %lld steps; KE/KE0 against the exact decay:", what, (long long)d.steps);
  for (size_t k = 0; k < d.ke.size(); k += every)
    std::printf(" t=%.2f %.4f (%.4f)", 0.01 * double(k), d.ke[k], std::exp(-0.01 * double(k) / time_constant));
  std::printf("\n%s\n", d.summary.c_str());
}

// The first 0.05 s, within 1 % of the exact decay: the solve keeps the flow incompressible without adding or
// losing energy of its own. With the one-sided solve (free_surface: true) the run blows up at 0.07 s; two-sided
// but aimed at rho0 instead of the mean density it pushes on a uniform excess (the lattice's kernel sum) that no
// pressure can remove and loses 60 % of its energy by 0.06 s.
TEST(TaylorGreen, DfsphFollowsTheExactDecayWithinOnePercentOverItsFirstTwentiethOfASecond) {
  const Decay d = run(0.02, 0.05);
  report("dfsph, 50 x 50", d, 1);
  for (size_t k = 1; k < d.ke.size(); ++k) {
    const double exact = std::exp(-0.01 * double(k) / time_constant);
    EXPECT_NEAR(d.ke[k] / exact, 1.0, 0.01) << "t = " << 0.01 * double(k);
  }
}

// The criterion: within 5 % of the reference over the first time constant (50 x 50 and 100 x 100).
TEST(TaylorGreenFine, DfsphFollowsTheExactDecayWithinFivePercentOverTheFirstTimeConstant) {
  const auto rows = reference();
  ASSERT_GE(rows.size(), 7u) << "the reference file's rows to t = 0.6 s";
  for (const double spacing : {0.02, 0.01}) {
    const Decay d = run(spacing, 0.63);
    const std::string what = "dfsph, d = " + std::to_string(spacing);
    report(what.c_str(), d, 10);
    for (const auto& [t, ke] : rows)
      if (t <= 0.63 + 1e-9) {
        EXPECT_NEAR(d.at(t) / ke, 1.0, 0.05) << "d = " << spacing << ", t = " << t;
      }
  }
}

}  // namespace
