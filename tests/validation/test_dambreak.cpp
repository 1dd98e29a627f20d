// 2D dam break against Martin & Moyce (1952): surge front Z = x/a against T = t sqrt(2 g / a), mass and particle
// count conserved, no particle leaves the tank. The experiment's release (a diaphragm that takes time to clear) is
// not in the model, so the comparison fits one release delay dT per experiment series (host/src/release_delay.hpp:
// the run at T - dT against the experiment at T, least squares, dT in [0, 0.3]) and prints the unshifted figures too.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "release_delay.hpp"
#include "scene_runner.hpp"

namespace {

using usph::host::FrontTrack;
using usph::host::ReleaseDelayFit;

struct Figures {
  double mean_rel = 0, worst_rel = 0;  // unshifted, against the a = 2.25 in series
  bool mass_exact = true;
  double penetration = 0;  // deepest fluid particle centre past a wall face, in particle spacings (0: inside)
  ReleaseDelayFit fit_large, fit_small;  // the fitted release delay against each series (2.25 in, 1.125 in)
};

double track_at(const FrontTrack& track, double T) { return usph::host::front_at(track, T); }

// The experiment's other column (a = 1.125 in): printed, not asserted, to show how far the two scales agree.
void compare_with_series(const std::vector<std::pair<double, double>>& track, const std::string& file) {
  double mean = 0.0, worst = 0.0;
  int points = 0;
  std::printf("  against %s:", file.substr(file.find_last_of('/') + 1).c_str());
  for (const auto& [T, Z] : validation::read_csv2(file)) {
    if (T > 3.0) break;
    const double rel = (track_at(track, T) - Z) / Z;
    std::printf(" T = %.3f %+.1f %%;", T, 100 * rel);
    mean += std::abs(rel), worst = std::max(worst, std::abs(rel)), ++points;
  }
  std::printf(" mean %.1f %%, worst %.1f %%\n", 100 * mean / std::max(1, points), 100 * worst);
}

// The fitted release delay against one series, printed with the errors it leaves.
ReleaseDelayFit fit_and_print(const FrontTrack& track, const std::string& file) {
  const FrontTrack ref = validation::read_csv2(file);
  const ReleaseDelayFit fit = usph::host::fit_release_delay(track, ref, 3.0);
  std::printf("  release delay fitted against %s: dT = %.4f%s; with it, mean %.1f %%, worst %.1f %% over %d points\n",
              file.substr(file.find_last_of('/') + 1).c_str(), fit.delay, fit.at_bound ? " (AT THE BOUND of [0, 0.3])" : "",
              100 * fit.errors.mean, 100 * fit.errors.worst, fit.errors.points);
  return fit;
}

// The front track as CSV (T, Z) in the working directory, for tools/dambreak_front_chart.py; written to a
// temporary name and renamed, so a reader never sees half a file.
void write_track(const std::vector<std::pair<double, double>>& track, double cells, const std::string& solver,
                 double delay) {
  char name[64];
  std::snprintf(name, sizeof name, "dambreak_front_%sa%g.csv", solver == "wcsph" ? "" : (solver + "_").c_str(), cells);
  const std::string tmp = std::string(name) + ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "w");
  bool ok = f != nullptr;
  if (f) {
    std::fprintf(f, "# usph dam break (examples/scenes/dambreak2d.yaml, %s), d = a/%g: surge front Z = x/a against "
                    "T = t sqrt(2 g / a)\n# release_delay: %.4f (fitted against Martin & Moyce a = 2.25 in)\nT,Z\n",
                 solver.c_str(), cells, delay);
    for (const auto& [T, Z] : track) std::fprintf(f, "%.4f,%.5f\n", T, Z);
    ok = std::fclose(f) == 0 && std::rename(tmp.c_str(), name) == 0;
  }
  std::printf(ok ? "  front track written to %s\n" : "  (could not write the front track %s)\n", name);
}

// A change to the shipped scene: scale multiplies every length (the column is 1 m wide as shipped), edit
// changes anything else before the plugins are resolved.
struct Variant {
  std::string name;
  double scale = 1.0;
  std::function<void(usph::host::SceneSpec&)> edit;
  std::string solver = "wcsph";  // the fluid's pressure_solver
};

// The fluid behavior's property, as if the scene file set it.
std::function<void(usph::host::SceneSpec&)> set_fluid(const std::string& property, double value) {
  return [=](usph::host::SceneSpec& s) {
    for (auto& b : s.behaviors)
      if (b.plugin == "fluid") b.node[property] = value;
  };
}

Figures run_dambreak(double spacing_over_a, const Variant& v = {}) {
  const std::string ref_file = std::string(USPH_REFDATA_DIR) + "/martin_moyce_1952_front_n2_2_a2.25in.csv";
  const auto ref = validation::read_csv2(ref_file);
  EXPECT_GE(ref.size(), 5u) << "cannot read " << ref_file;
  auto run = validation::load(std::string(USPH_SOURCE_DIR) + "/examples/scenes/dambreak2d.yaml",
                              spacing_over_a * v.scale, [&](usph::host::SceneSpec& s) {
                                for (auto& set : s.sets)
                                  for (size_t k = 0; k < 3; ++k)
                                    set.shape.min[k] *= v.scale, set.shape.max[k] *= v.scale;
                                // Speeds scale with sqrt(g a).
                                s.max_speed *= std::sqrt(v.scale);
                                for (auto& b : s.behaviors)
                                  if (b.plugin == "fluid") b.node["pressure_solver"] = v.solver;
                                if (v.edit) v.edit(s);
                              });
  usph::core::Simulation& sim = *run->sim;
  sim.setup();
  const double spacing = run->scene.spacing;
  const double a = 1.0 * v.scale, g = 9.81, tscale = std::sqrt(2 * g / a);
  const int column = validation::set_index(sim, "column");
  const auto& ps = sim.particles();
  auto fluid_mass = [&] {
    double m = 0;
    for (int32_t i = 0; i < ps.size(); ++i)
      if (ps.sets()[i] == column) m += ps.channel(ps.mass).reals()[i];
    return m;
  };
  const double m0 = fluid_mass();
  const int32_t n0 = ps.size();
  Figures f;
  int points = 0;
  std::printf("dam break d = %g m (a/%g), %s%s%s:\n", spacing, a / spacing, v.solver.c_str(), v.name.empty() ? "" : ", ",
              v.name.c_str());
  auto front_now = [&] {
    double front = -1e9;
    for (int32_t i = 0; i < ps.size(); ++i)
      if (ps.sets()[i] == column) {
        front = std::max(front, ps.x(0)[i]);
        const double past = std::max({-ps.x(0)[i], ps.x(0)[i] - 8.0 * a, -ps.x(1)[i]});
        f.penetration = std::max(f.penetration, past / spacing);
      }
    return front / a;
  };
  // The front is sampled every 0.02 in T as well, to express the gap to the experiment as a time lag.
  std::vector<std::pair<double, double>> track{{0.0, front_now()}};
  double lag_sum = 0.0;
  for (const auto& [T, Z] : ref) {
    if (T > 3.0) break;
    for (double Ts = track.back().first + 0.02; Ts < T; Ts += 0.02) {
      sim.advance_to(Ts / tscale);
      track.emplace_back(Ts, front_now());
    }
    sim.advance_to(T / tscale);
    const double front = front_now();
    track.emplace_back(T, front);
    const double rel = (front - Z) / Z;
    // Lag: how much earlier (in T) the simulated front reached the experiment's Z.
    double reached = T;
    for (size_t k = 1; k < track.size(); ++k)
      if (track[k].second >= Z) {
        const auto& [T0, Z0] = track[k - 1];
        const auto& [T1, Z1] = track[k];
        reached = T0 + (T1 - T0) * (Z - Z0) / std::max(Z1 - Z0, 1e-12);
        break;
      }
    std::printf("  T = %.3f: Z = %.3f, experiment %.3f, relative error %+.1f %%; the run reached Z = %.3f at T = %.3f "
                "(%+.3f)\n", T, front, Z, 100 * rel, Z, reached, reached - T);
    lag_sum += T - reached;
    f.mean_rel += std::abs(rel);
    f.worst_rel = std::max(f.worst_rel, std::abs(rel));
    ++points;
  }
  // Sample on to T = 3 so the track covers every point of the a = 1.125 in series as well.
  for (double Ts = track.back().first + 0.02; Ts <= 3.0 + 1e-9; Ts += 0.02) {
    sim.advance_to(Ts / tscale);
    track.emplace_back(Ts, front_now());
  }
  compare_with_series(track, std::string(USPH_REFDATA_DIR) + "/martin_moyce_1952_front_n2_2_a1.125in.csv");
  f.fit_large = fit_and_print(track, ref_file);
  f.fit_small = fit_and_print(track, std::string(USPH_REFDATA_DIR) + "/martin_moyce_1952_front_n2_2_a1.125in.csv");
  if (v.name.empty()) write_track(track, a / spacing, v.solver, f.fit_large.delay);
  // Front speed dZ/dT between the last two points, run against experiment.
  if (points >= 2) {
    const auto& e1 = ref[size_t(points - 2)];
    const auto& e2 = ref[size_t(points - 1)];
    const double run_speed = (track_at(track, e2.first) - track_at(track, e1.first)) / (e2.first - e1.first);
    std::printf("  front speed dZ/dT from T = %.3f to %.3f: run %.3f, experiment %.3f (ratio %.3f)\n", e1.first,
                e2.first, run_speed, (e2.second - e1.second) / (e2.first - e1.first),
                run_speed / ((e2.second - e1.second) / (e2.first - e1.first)));
  }
  std::printf("  mean time lead of the run over the experiment: %.3f in T (%.1f ms at the experiment's a = 2.25 in)\n",
              lag_sum / std::max(1, points), 1e3 * lag_sum / std::max(1, points) / std::sqrt(2 * g / 0.05715));
  f.mean_rel /= std::max(1, points);
  f.mass_exact = fluid_mass() == m0 && ps.size() == n0;
  std::printf("  unshifted: mean relative error %.1f %%, worst %.1f %% over %d points (T <= 3), %lld steps\n", 100 * f.mean_rel,
              100 * f.worst_rel, points, (long long)sim.steps());
  if (f.penetration > 0.0) std::printf("  a fluid particle centre went %.2f d past a wall face\n", f.penetration);
  return f;
}

}  // namespace

// Coarse (a/25) in the default suite: the front within 20 % at every point (the resolution's own error is
// several per cent; see the fine test for the criterion), and a release delay inside its bounds.
TEST(DamBreak, CoarseFrontFollowsMartinMoyceAndMassIsConserved) {
  const Figures f = run_dambreak(0.04);
  EXPECT_LT(f.worst_rel, 0.20);
  EXPECT_FALSE(f.fit_large.at_bound) << "dT = " << f.fit_large.delay;
  EXPECT_FALSE(f.fit_small.at_bound) << "dT = " << f.fit_small.delay;
  EXPECT_EQ(f.penetration, 0.0) << "a particle left the tank";
  EXPECT_TRUE(f.mass_exact) << "fluid mass or particle count changed";
}

// The criterion (the DFSPH issue, section 1): against each series, one release delay inside [0, 0.3] (not at a
// bound), after which every point with T <= 3 is within 5 % at a/100; converged: the delays fitted at a/50 and
// a/100 differ by at most 0.03.
void expect_criterion(const std::string& solver) {
  Variant v;
  v.solver = solver;
  const Figures coarse = run_dambreak(0.02, v);
  const Figures fine = run_dambreak(0.01, v);
  for (const auto* f : {&coarse, &fine}) {
    EXPECT_FALSE(f->fit_large.at_bound) << solver << ": dT = " << f->fit_large.delay;
    EXPECT_FALSE(f->fit_small.at_bound) << solver << ": dT = " << f->fit_small.delay;
  }
  EXPECT_LE(fine.fit_large.errors.worst, 0.05) << solver << " a/100 against a = 2.25 in, dT = " << fine.fit_large.delay;
  EXPECT_LE(fine.fit_small.errors.worst, 0.05) << solver << " a/100 against a = 1.125 in, dT = " << fine.fit_small.delay;
  EXPECT_LE(std::abs(coarse.fit_large.delay - fine.fit_large.delay), 0.03) << solver << ": a/50 against a/100";
  EXPECT_LE(std::abs(coarse.fit_small.delay - fine.fit_small.delay), 0.03) << solver << ": a/50 against a/100";
  EXPECT_EQ(fine.penetration, 0.0) << "a particle left the tank";
  EXPECT_TRUE(fine.mass_exact);
  std::printf("%s: dT a/50 %.4f, a/100 %.4f (2.25 in); %.4f, %.4f (1.125 in); unshifted worst at a/100 %.1f %%\n",
              solver.c_str(), coarse.fit_large.delay, fine.fit_large.delay, coarse.fit_small.delay,
              fine.fit_small.delay, 100 * fine.worst_rel);
}

TEST(DamBreakFine, FrontWithinFivePercentAfterTheFittedReleaseDelay) {
  if (!std::getenv("USPH_FINE")) GTEST_SKIP() << "fine resolution runs under the validation_fine label";
  expect_criterion("wcsph");
}

TEST(DamBreakFine, DfsphFrontWithinFivePercentAfterTheFittedReleaseDelay) {
  if (!std::getenv("USPH_FINE")) GTEST_SKIP() << "fine resolution runs under the validation_fine label";
  expect_criterion("dfsph");
}

// The fine run's lead over the experiment under other settings and at the experiment's own scale (a = 2.25 in,
// water viscosity, free slip and no-slip walls): printed for the README's table. Each variant must still
// conserve mass, and no fluid particle may reach the wall's first layer of particles (half a spacing past the
// wall face); the Wendland C2 variant comes 0.09 d past the face by T = 3, a known failure mode.
TEST(DamBreakFineSensitivity, OtherSettingsConserveMassAndPrintTheirLead) {
  if (!std::getenv("USPH_FINE")) GTEST_SKIP() << "fine resolution runs under the validation_fine label";
  const double experiment = 2.25 * 0.0254;
  const std::vector<Variant> variants = {
      {"artificial_viscosity 0.05", 1.0, set_fluid("artificial_viscosity", 0.05)},
      {"artificial_viscosity 0.2", 1.0, set_fluid("artificial_viscosity", 0.2)},
      {"speed_of_sound 125 m/s", 1.0, set_fluid("speed_of_sound", 125.0)},
      {"Wendland C2, support 3d, 3 wall layers", 1.0,
       [](usph::host::SceneSpec& s) {
         s.kernel = USPH_KERNEL_WENDLAND_C2;
         s.support_factor = 3.0;
         for (auto& set : s.sets)
           if (set.boundary) set.shape.layers = 3;
       }},
      {"a = 2.25 in, free slip", experiment, {}},
      {"a = 2.25 in, boundary_viscosity 1e-6 m^2/s", experiment, set_fluid("boundary_viscosity", 1.0e-6)},
      {"xsph 0.5", 1.0, set_fluid("xsph", 0.5)},
  };
  std::vector<std::pair<std::string, double>> table;
  for (const Variant& v : variants) {
    const Figures f = run_dambreak(0.01, v);
    EXPECT_LT(f.penetration, 0.5) << v.name << ": a fluid particle reached the wall's particles";
    EXPECT_TRUE(f.mass_exact) << v.name << ": fluid mass or particle count changed";
    table.emplace_back(v.name, f.worst_rel);
  }
  std::printf("a/100, largest |relative error| of the front against Martin & Moyce a = 2.25 in (T <= 3):\n");
  for (const auto& [name, worst] : table) std::printf("  %-45s %.1f %%\n", name.c_str(), 100 * worst);
}
