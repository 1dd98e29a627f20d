// Cloth (plugins/cloth): a hanging strip's pendulum period and its energy over 10 s, the elastic catenary of a strip
// pinned at both ends (Irvine 1981), a sheet stretching under its own weight, a cantilevered strip's bending, and
// the momentum of a free sheet.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "elastic_measures.hpp"
#include "scene_runner.hpp"

namespace {

const std::string scenes = std::string(USPH_SOURCE_DIR) + "/tests/validation/scenes/";
constexpr double g = 9.81;

double cloth_energy(const usph::core::Simulation& sim) {
  const double* e = validation::real_channel(sim, "cloth_energy");
  double sum = 0.0;
  for (int32_t i = 0; i < sim.particles().size(); ++i) sum += e[i];
  return sum;
}

double potential_energy(const usph::core::Simulation& sim) {
  const auto& ps = sim.particles();
  const double* m = ps.channel(ps.mass).reals();
  double e = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i) e += m[i] * g * ps.x(1)[i];
  return e;
}

double max_stretch(const usph::core::Simulation& sim) {
  const double* s = validation::real_channel(sim, "cloth_stretch");
  double m = 0.0;
  for (int32_t i = 0; i < sim.particles().size(); ++i) m = std::max(m, s[i]);
  return m;
}

// Centre of mass along axis a.
double centre(const usph::core::Simulation& sim, int a) {
  const auto& ps = sim.particles();
  const double* m = ps.channel(ps.mass).reals();
  double mx = 0.0, M = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i) mx += m[i] * ps.x(a)[i], M += m[i];
  return mx / M;
}

// Lowest angular frequency of n equal masses hanging on inextensible links of length d below a fixed point:
// m u_k'' = T_{k+1} (u_{k+1} - u_k) / d - T_k (u_k - u_{k-1}) / d, T_k = m g (n - k + 1).
double discrete_chain_omega(int n, double d) {
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  for (int k = 1; k <= n; ++k) {
    const double above = g * (n - k + 1) / d, below = k < n ? g * (n - k) / d : 0.0;
    K(k - 1, k - 1) = above + below;
    if (k < n) K(k - 1, k) = K(k, k - 1) = -below;
  }
  return std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues().minCoeff());
}

}  // namespace

// The strip swings as a hanging chain: period within 3 % of the continuum's 4 pi / (j_01 sqrt(g / L)) and within 1 %
// of the discrete chain's. Undamped, its energy (kinetic, gravity, springs) oscillates (the release from the
// unstretched state rings the stretch mode; symplectic Euler's energy error is bounded) but does not grow over 10 s:
// the least-squares trend stays under 1 % of the swing's kinetic energy and the last 2 s swing no wider than the
// first 2 s (10 % margin).
TEST(ClothHangingString, PendulumPeriodAndEnergy) {
  auto run = validation::load(scenes + "cloth_hanging_string.yaml", 0.05);
  auto& sim = *run->sim;
  sim.setup();
  const double L = 1.0, d = 0.05;
  const double e0 = validation::kinetic_energy(sim) + potential_energy(sim) + cloth_energy(sim);
  const double swing = validation::kinetic_energy(sim);
  double e_max = e0, e_min = e0, stretch = 0.0, prev = centre(sim, 0), t_prev = 0.0;
  std::vector<double> crossings;
  std::vector<std::pair<double, double>> samples;  // (t, E - E0)
  for (int k = 1; k * 1e-3 <= 10.0 + 1e-12; ++k) {
    sim.advance_to(k * 1e-3);
    const double e = validation::kinetic_energy(sim) + potential_energy(sim) + cloth_energy(sim);
    e_max = std::max(e_max, e), e_min = std::min(e_min, e), stretch = std::max(stretch, max_stretch(sim));
    samples.emplace_back(sim.time(), e - e0);
    const double x = centre(sim, 0);
    if (prev > 0.0 && x <= 0.0) crossings.push_back(t_prev + (sim.time() - t_prev) * prev / (prev - x));
    prev = x, t_prev = sim.time();
  }
  ASSERT_GE(crossings.size(), 5u);
  // Growth: the least-squares trend of E over the run, and the envelope |E - E0| of the last 2 s against the first 2 s.
  double st = 0.0, se = 0.0, stt = 0.0, ste = 0.0, first = 0.0, last = 0.0;
  for (const auto& [t, e] : samples) {
    st += t, se += e, stt += t * t, ste += t * e;
    if (t <= 2.0) first = std::max(first, std::abs(e));
    if (t >= 8.0) last = std::max(last, std::abs(e));
  }
  const double ns = double(samples.size()), trend = 10.0 * (ns * ste - st * se) / (ns * stt - st * st);
  const double T = (crossings.back() - crossings.front()) / double(crossings.size() - 1);
  const double continuum = 4.0 * M_PI / (2.404825557695773 * std::sqrt(g / L));
  const double discrete = 2.0 * M_PI / discrete_chain_omega(int(std::lround(L / d)), d);
  std::printf("hanging strip: %d particles, %lld steps, period %.4f s over %zu crossings (continuum chain %.4f s, "
              "%+.2f %%; discrete chain of %ld masses %.4f s, %+.2f %%), largest strain %.2e; energy relative to the "
              "swing's %.3g J/m: max %+.3f %%, min %+.3f %%, trend over 10 s %+.3f %%, envelope first 2 s %.3f %%, "
              "last 2 s %.3f %%\n",
              sim.particles().size(), static_cast<long long>(sim.steps()), T, crossings.size(), continuum,
              100.0 * (T / continuum - 1.0), std::lround(L / d), discrete, 100.0 * (T / discrete - 1.0), stretch, swing,
              100.0 * (e_max - e0) / swing, 100.0 * (e_min - e0) / swing, 100.0 * trend / swing, 100.0 * first / swing,
              100.0 * last / swing);
  EXPECT_NEAR(T, continuum, 0.03 * continuum);
  EXPECT_NEAR(T, discrete, 0.01 * discrete);
  EXPECT_LE(trend, 0.01 * swing) << "the undamped strip gains energy";
  EXPECT_LE(last, 1.1 * first) << "the energy's oscillation grows";
}

namespace {

// Irvine's elastic catenary, symmetric: unstretched length L0, span S, weight per length w, axial stiffness EA.
// The horizontal tension H solves H L0 / EA + (2 H / w) asinh(V / H) = S with V = w L0 / 2; the sag at mid-span is
// w L0^2 / (8 EA) + (sqrt(H^2 + V^2) - H) / w.
double elastic_catenary_sag(double L0, double S, double w, double EA) {
  const double V = 0.5 * w * L0;
  auto span = [&](double H) { return H * L0 / EA + 2.0 * H / w * std::asinh(V / H); };
  double lo = 1e-9, hi = 1e9;
  for (int k = 0; k < 200; ++k) {
    const double mid = std::sqrt(lo * hi);
    (span(mid) < S ? lo : hi) = mid;
  }
  const double H = std::sqrt(lo * hi);
  return w * L0 * L0 / (8.0 * EA) + (std::sqrt(H * H + V * V) - H) / w;
}

}  // namespace

// A strip pinned taut at both ends sags by its own stretch: mid-span sag within 5 % of the elastic catenary.
TEST(ClothCatenary, SagMatchesElasticCatenary) {
  auto run = validation::load(scenes + "cloth_catenary.yaml", 0.02);
  auto& sim = *run->sim;
  sim.setup();
  sim.advance_to(3.0);
  const auto& ps = sim.particles();
  double lowest = 0.0, speed = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i) {
    lowest = std::min(lowest, ps.x(1)[i]);
    speed = std::max(speed, std::hypot(ps.v(0)[i], ps.v(1)[i]));
  }
  const double rho_A = 7.5 * 0.02, Y = 1000.0;
  const double expected = elastic_catenary_sag(1.0, 1.0, rho_A * g, Y);
  std::printf("catenary: %d particles, %lld steps, mid-span sag %.5f m (elastic catenary %.5f m, %+.2f %%), largest "
              "strain %.2e, fastest particle %.2e m/s at the end\n",
              ps.size(), static_cast<long long>(sim.steps()), -lowest, expected, 100.0 * (-lowest / expected - 1.0),
              max_stretch(sim), speed);
  EXPECT_LT(speed, 1e-3) << "not at rest";
  EXPECT_NEAR(-lowest, expected, 0.05 * expected);
}

// A sheet pinned along its top edge stretches under its own weight: the bottom row's mean drop within 5 % of
// rho_A g L (L + d) / (2 Y) (uniaxial stress in the membrane the particles represent).
TEST(ClothHangingSheet, StretchMatchesMembrane) {
  auto run = validation::load(scenes + "cloth_hanging_sheet.yaml", 0.02);
  auto& sim = *run->sim;
  sim.setup();
  const auto& ps = sim.particles();
  std::vector<int64_t> bottom;
  for (int32_t i = 0; i < ps.size(); ++i)
    if (ps.x(1)[i] < -0.5 + 1e-6) bottom.push_back(ps.ids()[i]);
  sim.advance_to(1.0);
  double drop = 0.0, width = 0.0, lo = 1e9, hi = -1e9;
  for (int64_t id : bottom) {
    const int32_t i = validation::index_of(sim, id);
    drop += -0.5 - ps.x(1)[i];
    lo = std::min(lo, ps.x(0)[i]), hi = std::max(hi, ps.x(0)[i]);
  }
  drop /= double(bottom.size()), width = hi - lo;
  const double rho_A = 7.5 * 0.02, L = 0.5, d = 0.02, Y = 50.0;
  const double expected = rho_A * g * L * (L + d) / (2.0 * Y);
  std::printf("hanging sheet: %d particles, %lld steps, bottom row drop %.5f m (membrane %.5f m, %+.2f %%), bottom "
              "width %.5f m (0.2 at rest), largest strain %.3f\n",
              ps.size(), static_cast<long long>(sim.steps()), drop, expected, 100.0 * (drop / expected - 1.0), width,
              max_stretch(sim));
  EXPECT_EQ(bottom.size(), 11u);
  EXPECT_NEAR(drop, expected, 0.05 * expected);
}

// A strip clamped at one end sags by its bending stiffness: the last particle's deflection within 2 % of
// Euler-Bernoulli for the strip the particles represent (measured: -0.16 % at d = 4 mm, 0.63 mm against 0.628 at 2 mm; taking
// the clamp at the last pinned particle instead, as if its cell did not bend, would be off by +8 % and +4 %).
namespace {
void cantilever(double d, double tolerance) {
  auto run = validation::load(scenes + "cloth_cantilever.yaml", d);
  auto& sim = *run->sim;
  sim.setup();
  const auto& ps = sim.particles();
  int64_t tip = -1;
  for (int32_t i = 0; i < ps.size(); ++i)
    if (ps.x(0)[i] > 0.1 - 1e-6) tip = ps.ids()[i];
  ASSERT_GE(tip, 0);
  sim.advance_to(0.3);
  const double deflection = -ps.x(1)[validation::index_of(sim, tip)];
  // The clamp acts d/2 behind the last pinned particle (whose own curvature term reaches the free strip), the strip
  // ends d/2 beyond the last particle: L_b = L + d, the last particle at x = L + d/2 from the clamp.
  const double q = 100.0 * d * g, B = 0.0417, x = 0.1 + 0.5 * d, Lb = 0.1 + d;
  const double expected = q * x * x * (x * x - 4.0 * Lb * x + 6.0 * Lb * Lb) / (24.0 * B);
  std::printf("cantilever strip: d = %g m, %d particles, %lld steps, tip deflection %.4e m (Euler-Bernoulli %.4e m, "
              "%+.2f %%)\n", d, ps.size(), static_cast<long long>(sim.steps()), deflection, expected, 100.0 * (deflection / expected - 1.0));
  EXPECT_NEAR(deflection, expected, tolerance * expected);
}
}  // namespace

TEST(ClothCantilever, TipMatchesEulerBernoulli) { cantilever(0.004, 0.02); }

// Internal forces only (stretch, bending, Kelvin-Voigt damping): total momentum constant to round-off.
TEST(ClothFreeSheet, MomentumIsConserved) {
  auto run = validation::load(scenes + "cloth_free_sheet.yaml", 0.02);
  auto& sim = *run->sim;
  sim.setup();
  auto momentum = [&] {
    const auto& ps = sim.particles();
    const double* m = ps.channel(ps.mass).reals();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int32_t i = 0; i < ps.size(); ++i) p += m[i] * Eigen::Vector3d(ps.v(0)[i], ps.v(1)[i], ps.v(2)[i]);
    return p;
  };
  const Eigen::Vector3d p0 = momentum();
  const double scale = std::sqrt(2.0 * validation::kinetic_energy(sim) * 7.5 * 0.02 * 0.02 * 0.02 * double(sim.particles().size()));
  sim.advance_to(0.2);
  const double drift = (momentum() - p0).norm();
  std::printf("free sheet: %d particles, %lld steps, momentum drift %.3e kg m/s against a momentum scale %.3e "
              "(relative %.2e), energy now %.4g J\n",
              sim.particles().size(), static_cast<long long>(sim.steps()), drift, scale, drift / scale,
              validation::kinetic_energy(sim) + cloth_energy(sim));
  EXPECT_LT(drift, 1e-12 * scale);
}

// examples/scenes/hanging_cloth.yaml at a coarse spacing (4 cm) to 0.8 s: no blow-up; the curtain's pinned corners
// stay put and it hangs its full height; the dropped sheet rests on the ball (its highest point within 2 d of the
// ball's top, and nothing below the tray's floor); the shower has poured.
TEST(ClothScenes, HangingClothRunsCoarse) {
  auto run = validation::load(std::string(USPH_SOURCE_DIR) + "/examples/scenes/hanging_cloth.yaml", 0.04);
  auto& sim = *run->sim;
  sim.setup();
  sim.advance_to(0.8);
  const auto& ps = sim.particles();
  const int curtain = validation::set_index(sim, "curtain"), drape = validation::set_index(sim, "drape");
  const int shower = validation::set_index(sim, "shower");
  double curtain_lo = 1e9, drape_hi = -1e9, drape_lo = 1e9, fastest = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i) {
    const double y = ps.x(1)[i];
    if (ps.sets()[i] == curtain) curtain_lo = std::min(curtain_lo, y);
    if (ps.sets()[i] == drape) drape_hi = std::max(drape_hi, y), drape_lo = std::min(drape_lo, y);
    fastest = std::max(fastest, std::hypot(ps.v(0)[i], ps.v(1)[i], ps.v(2)[i]));
  }
  std::printf("hanging cloth (d = 4 cm): %d particles (%d of water), %lld steps to 0.8 s; curtain down to y = %.3f m, "
              "dropped sheet from %.3f to %.3f m (ball top 0.6 m), fastest particle %.2f m/s\n",
              ps.size(), sim.sets()[size_t(shower)].count, static_cast<long long>(sim.steps()), curtain_lo, drape_lo,
              drape_hi, fastest);
  EXPECT_NEAR(curtain_lo, 1.1 - 0.6, 0.04 * 0.6) << "the curtain does not hang its height";
  EXPECT_NEAR(drape_hi, 0.6, 2 * 0.04) << "the sheet does not rest on the ball";
  EXPECT_GT(drape_lo, 0.0) << "the sheet went through the tray";
  EXPECT_GT(sim.sets()[size_t(shower)].count, 100);
  EXPECT_LT(fastest, 10.0);
}

// examples/scenes/dress.yaml (the paper's figure 8) at a coarse spacing (3 cm) to time `end`: no blow-up; the
// waistband turns with the body (its particles where the body's motion puts them); paint has been emitted onto the
// skirt and at least 80 % of it is held within 2 H of a skirt particle; at most 2 % of it has been flung past the
// floor's edge (it then falls on: the scene has no particle removal).
static void check_dress(double end) {
  auto run = validation::load(std::string(USPH_SOURCE_DIR) + "/examples/scenes/dress.yaml", 0.03);
  auto& sim = *run->sim;
  sim.setup();
  sim.advance_to(end);
  const auto& ps = sim.particles();
  const int skirt = validation::set_index(sim, "skirt"), paint = validation::set_index(sim, "paint");
  const double H = sim.support();
  int held = 0, painted = 0, fallen = 0;
  double fastest = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i) {
    // Paint flung past the floor's edge falls on for ever (nothing removes it): counted apart, not a blow-up.
    if (ps.x(1)[i] < -0.1) {
      ++fallen;
      continue;
    }
    fastest = std::max(fastest, std::hypot(ps.v(0)[i], ps.v(1)[i], ps.v(2)[i]));
    if (ps.sets()[i] != paint) continue;
    ++painted;
    for (int32_t j = 0; j < ps.size(); ++j)
      if (ps.sets()[j] == skirt && std::hypot(ps.x(0)[i] - ps.x(0)[j], ps.x(1)[i] - ps.x(1)[j], ps.x(2)[i] - ps.x(2)[j]) < 2.0 * H) {
        ++held;
        break;
      }
  }
  // The waistband's radius about the body's axis (x offset 0.05 sin(4 t)) stays the tube's 0.14 m.
  const double cx = 0.05 * std::sin(4.0 * end);
  double worst = 0.0;
  int band = 0;
  for (int32_t i = 0; i < ps.size(); ++i)
    if (ps.sets()[i] == skirt && ps.pins()[i] == 2)
      ++band, worst = std::max(worst, std::abs(std::hypot(ps.x(0)[i] - cx, ps.x(2)[i]) - 0.14));
  std::printf("dress (d = 3 cm): %d particles, %lld steps to %g s; %d paint particles, %d (%.0f %%) held within 2 H "
              "of the skirt; waistband of %d particles off its circle by at most %.1e m; fastest particle on the stage %.2f m/s; "
              "%d fell past the floor's edge\n",
              ps.size(), static_cast<long long>(sim.steps()), end, painted, held, 100.0 * held / std::max(1, painted), band,
              worst, fastest, fallen);
  EXPECT_GT(painted, 100);
  EXPECT_GE(double(held), 0.8 * painted);
  EXPECT_GT(band, 10);
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(fastest, 10.0);
  EXPECT_LE(fallen, painted / 50);
}

// In the default suite to 0.6 s; to the scene's end (3 s, 37,950 steps, about 2.5 minutes) under validation_fine.
TEST(ClothScenes, DressRunsCoarse) { check_dress(0.6); }
TEST(ClothScenesFine, DressRunsCoarseToItsEnd) { check_dress(3.0); }
