// Elastic solids (plugins/elastic): the oscillating plate of Gray, Monaghan & Swift 2001 against plate theory, its
// energy over ten periods, patch tests (uniform stretch, rigid rotation) and the plastic return rule.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "elastic_measures.hpp"
#include "scene_runner.hpp"

namespace {

const std::string examples = std::string(USPH_SOURCE_DIR) + "/examples/scenes/";
const std::string scenes = std::string(USPH_SOURCE_DIR) + "/tests/validation/scenes/";
bool fine() { return std::getenv("USPH_FINE") != nullptr; }

// Period of y(t) from its upward crossings of the rest value, linearly interpolated.
double crossing_period(const std::vector<std::pair<double, double>>& y, double rest, int& crossings) {
  std::vector<double> times;
  for (size_t k = 1; k < y.size(); ++k) {
    const double a = y[k - 1].second - rest, b = y[k].second - rest;
    if (a < 0.0 && b >= 0.0) times.push_back(y[k - 1].first + (y[k].first - y[k - 1].first) * a / (a - b));
  }
  crossings = int(times.size());
  return times.size() < 2 ? NAN : (times.back() - times.front()) / double(times.size() - 1);
}

void plate(double spacing, int periods, double tolerance) {
  auto run = validation::load(examples + "oscillating_plate.yaml", spacing);
  auto& sim = *run->sim;
  sim.setup();
  const int64_t tip = validation::nearest_id(sim, 0.2 - 0.5 * spacing, 0.5 * spacing);
  const double rest = sim.particles().x(1)[validation::index_of(sim, tip)];
  const double e0 = validation::kinetic_energy(sim) + validation::elastic_energy(sim);
  const double period = 0.2541, end = periods * period;
  std::vector<std::pair<double, double>> y;
  double amplitude = 0.0, e_max = e0;
  for (int k = 1; k * 5e-4 <= end + 1e-12; ++k) {
    sim.advance_to(k * 5e-4);
    const double yt = sim.particles().x(1)[validation::index_of(sim, tip)];
    y.emplace_back(sim.time(), yt);
    amplitude = std::max(amplitude, std::abs(yt - rest));
    e_max = std::max(e_max, validation::kinetic_energy(sim) + validation::elastic_energy(sim));
  }
  const double e_end = validation::kinetic_energy(sim) + validation::elastic_energy(sim);
  int crossings = 0;
  const double T = crossing_period(y, rest, crossings);
  std::printf("oscillating plate: d = %g m (%.0f particles across H = 0.02 m), %lld steps, period %.4f s over %d "
              "crossings (plate theory %.4f s, error %+.2f %%), tip amplitude %.4f m, energy %.5g -> %.5g J/m "
              "(max %.5g, end/start %.4f)\n",
              spacing, 0.02 / spacing, static_cast<long long>(sim.steps()), T, crossings, period,
              100.0 * (T - period) / period, amplitude, e0, e_end, e_max, e_end / e0);
  EXPECT_GE(crossings, periods - 1);
  EXPECT_NEAR(T, period, tolerance * period);
  EXPECT_LE(e_max, 1.01 * e0) << "the plate's energy grew";
}

}  // namespace

// Coarse: 5 particles across the plate (support 1.5 d, as the scene), four periods: period within 8 %, energy
// never above 1 % of the start.
TEST(OscillatingPlate, PeriodMatchesPlateTheoryCoarse) { plate(0.004, 4, 0.08); }

// Fine: 10 particles across, ten periods: period within 3 %, no growth of energy.
TEST(OscillatingPlateFine, PeriodMatchesPlateTheoryFine) {
  if (!fine()) GTEST_SKIP() << "set USPH_FINE=1 (ctest -L validation_fine)";
  plate(0.002, 10, 0.03);
}

namespace {

// The tip's settled deflection (the scene's damping, 160 1/s, damps the first mode critically) against
// Euler-Bernoulli w L^4 / (8 E' I), and the tip at rest by then.
void cantilever(double spacing, double tolerance) {
  auto run = validation::load(examples + "cantilever.yaml", spacing);
  auto& sim = *run->sim;
  sim.setup();
  const int64_t tip = validation::nearest_id(sim, 0.2 - 0.5 * spacing, 0.5 * spacing);
  const double y0 = sim.particles().x(1)[validation::index_of(sim, tip)];
  const double nu = 0.3975, E = 2e7 / (1.0 - nu * nu), expected = 1.5 * 1000.0 * 9.81 * std::pow(0.2, 4) / (E * 0.02 * 0.02);
  double lowest = 0.0;
  for (int k = 1; k <= 250; ++k) {
    sim.advance_to(k * 1e-3);
    lowest = std::min(lowest, sim.particles().x(1)[validation::index_of(sim, tip)] - y0);
  }
  const int32_t i = validation::index_of(sim, tip);
  const double settled = y0 - sim.particles().x(1)[i], speed = std::hypot(sim.particles().v(0)[i], sim.particles().v(1)[i]);
  std::printf("cantilever: d = %g m (%.0f particles across), %lld steps, tip deflection at 0.25 s %.4f mm "
              "(Euler-Bernoulli %.4f mm, error %+.2f %%), deepest %.4f mm, tip speed %.2e m/s\n", spacing, 0.02 / spacing,
              static_cast<long long>(sim.steps()), 1e3 * settled, 1e3 * expected,
              100.0 * (settled - expected) / expected, -1e3 * lowest, speed);
  EXPECT_NEAR(settled, expected, tolerance * expected);
  // Settled: the tip moves less than a thousandth of the deflection per period of the first mode.
  EXPECT_LT(speed * 0.0804, 1e-3 * expected);
}

}  // namespace

// Coarse: 5 particles across, within 15 % (the corrected-gradient plate is too soft in bending at this resolution:
// +10.4 % measured; the gate is set after measuring, the 5 % gate is the fine test's).
TEST(Cantilever, StaticDeflectionMatchesEulerBernoulliCoarse) { cantilever(0.004, 0.15); }

// Fine: 16 particles across (about 4 minutes): within 5 % (+2.4 % measured).
TEST(CantileverFine, StaticDeflectionMatchesEulerBernoulliFine) {
  if (!fine()) GTEST_SKIP() << "set USPH_FINE=1 (ctest -L validation_fine)";
  cantilever(0.00125, 0.05);
}

namespace {

// Rest positions by global id, taken after setup.
std::vector<Eigen::Vector3d> rest_positions(const usph::core::Simulation& sim) {
  const auto& ps = sim.particles();
  std::vector<Eigen::Vector3d> X(size_t(ps.size()));
  for (int32_t i = 0; i < ps.size(); ++i) X[size_t(ps.ids()[i])] = {ps.x(0)[i], ps.x(1)[i], ps.x(2)[i]};
  return X;
}

// Moves every particle to x = F X (its rest position about the origin) at rest and takes one step of 1e-7 s, whose
// deformation pass sees exactly that configuration.
void impose(usph::core::Simulation& sim, const std::vector<Eigen::Vector3d>& X, const Eigen::Matrix3d& F) {
  auto& ps = sim.particles();
  for (int32_t i = 0; i < ps.size(); ++i) {
    const Eigen::Vector3d y = F * X[size_t(ps.ids()[i])];
    for (int a = 0; a < 3; ++a) ps.x(a)[i] = y(a), ps.v(a)[i] = 0.0;
  }
  sim.advance_to(sim.time() + 1e-7);
}

// sigma = 2 mu eps + lambda tr(eps) I in D dimensions (plane strain in 2D), for E = 100 kPa, nu = 0.3.
Eigen::Matrix3d hooke(const Eigen::Matrix3d& eps, int dims) {
  const double E = 1e5, nu = 0.3, lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  if (dims == 2) I(2, 2) = 0.0;
  return 2.0 * mu * eps + lambda * eps.trace() * I;
}

// Largest deviation of any particle's P from `expected`, relative to |expected| (or to E when it is 0).
double worst_stress_error(const usph::core::Simulation& sim, const Eigen::Matrix3d& expected, int dims) {
  const double scale = expected.norm() > 0.0 ? expected.norm() : 1e5;
  double worst = 0.0;
  for (int32_t i = 0; i < sim.particles().size(); ++i)
    worst = std::max(worst, (validation::piola_stress(sim, i, dims) - expected).norm() / scale);
  return worst;
}

void stretch_and_rotate(const std::string& scene, int dims) {
  auto run = validation::load(scenes + scene, 0.01);
  auto& sim = *run->sim;
  sim.setup();
  const auto X = rest_positions(sim);
  // A uniform stretch and shear (small, so the corotated strain is the linear one to second order only through S).
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 0) = 1.02, F(1, 1) = 0.99, F(0, 1) = F(1, 0) = 0.005;
  if (dims == 3) F(2, 2) = 1.01, F(1, 2) = F(2, 1) = -0.004;
  impose(sim, X, F);
  // F symmetric positive definite: R = I, S = F, P = sigma(F - I).
  const Eigen::Matrix3d eps = F - Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d P = hooke(eps, dims);
  const double stretch_error = worst_stress_error(sim, P, dims);
  // The same stretch turned by 40 degrees about z (and about x in 3D): P = R sigma.
  const double a = 40.0 * M_PI / 180.0;
  Eigen::Matrix3d R = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  if (dims == 3) R = R * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  impose(sim, X, R * F);
  const double rotated_error = worst_stress_error(sim, R * P, dims);
  // A rigid rotation of the rest shape: no stress at all.
  impose(sim, X, R);
  const double rigid = worst_stress_error(sim, Eigen::Matrix3d::Zero(), dims);
  std::printf("patch tests %dD (%d particles): uniform stretch, worst |P - P_exact|/|P| = %.2e; stretched and turned "
              "%.2e; rigid rotation |P|/E = %.2e\n",
              dims, sim.particles().size(), stretch_error, rotated_error, rigid);
  EXPECT_LT(stretch_error, 1e-6);
  EXPECT_LT(rotated_error, 1e-6);
  EXPECT_LT(rigid, 1e-10);
}

}  // namespace

// Every particle, surface and corners included, has the exact uniform stress (the corrected gradient reproduces a
// linear field), the same stress turned with the body, and no stress under a rigid rotation.
TEST(ElasticPatch, UniformStretchAndRigidRotation2D) { stretch_and_rotate("elastic_block_2d.yaml", 2); }
TEST(ElasticPatch, UniformStretchAndRigidRotation3D) { stretch_and_rotate("elastic_block_3d.yaml", 3); }

// Stretched 5 % in x past a yield of 1 % deviatoric strain, the instant return leaves eps_p = (1 - k/|s|) s, s the
// deviator of the elastic strain; at x = (I + eps_p) X the block is then stress-free: its permanent set.
TEST(ElasticPlasticity, StretchPastTheLimitLeavesThePermanentSetOfTheReturnRule) {
  auto run = validation::load(scenes + "plastic_block_2d.yaml", 0.01);
  auto& sim = *run->sim;
  sim.setup();
  const auto X = rest_positions(sim);
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 0) = 1.05;
  impose(sim, X, F);
  const Eigen::Matrix2d eps = F.topLeftCorner<2, 2>() - Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d s = eps - eps.trace() / 2.0 * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d eps_p = (1.0 - 0.01 / s.norm()) * s;
  double worst = 0.0;
  for (int32_t i = 0; i < sim.particles().size(); ++i)
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c)
        worst = std::max(worst, std::abs(validation::real_channel(sim, "elastic_plastic_strain", uint32_t(3 * r + c))[i] -
                                         eps_p(r, c)));
  // From the stretched shape straight to the permanent set (the rest shape would yield back): no stress there.
  Eigen::Matrix3d set = Eigen::Matrix3d::Identity();
  set.topLeftCorner<2, 2>() += eps_p;
  impose(sim, X, set);
  const double at_set = worst_stress_error(sim, Eigen::Matrix3d::Zero(), 2);
  std::printf("plasticity: eps_p xx %.6f (rule %.6f), worst component error %.2e; |P|/E at the permanent set %.2e\n",
              validation::real_channel(sim, "elastic_plastic_strain", 0)[0], eps_p(0, 0), worst, at_set);
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(at_set, 1e-9);
}

namespace {
// Angular momentum about the centre of mass (2D, kg m^2/s per metre of depth).
double angular_momentum(const usph::core::Simulation& sim) {
  const auto& ps = sim.particles();
  const double* m = ps.channel(ps.mass).reals();
  double M = 0.0, cx = 0.0, cy = 0.0, l = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i) M += m[i], cx += m[i] * ps.x(0)[i], cy += m[i] * ps.x(1)[i];
  cx /= M, cy /= M;
  for (int32_t i = 0; i < ps.size(); ++i)
    l += m[i] * ((ps.x(0)[i] - cx) * ps.v(1)[i] - (ps.x(1)[i] - cy) * ps.v(0)[i]);
  return l;
}
}  // namespace

// Ten revolutions of a free spinning square: total energy within 1 % of the start, angular momentum to 1e-9 relative,
// and the shape, after the best rigid fit (Kabsch), within a tenth of a particle spacing of the rest shape (RMS).
TEST(ElasticSpin, FreeSpinningSquareKeepsItsShapeAndEnergy) {
  auto run = validation::load(scenes + "elastic_spinning_square.yaml", 0.02);
  auto& sim = *run->sim;
  sim.setup();
  const auto X = rest_positions(sim);
  const double e0 = validation::kinetic_energy(sim) + validation::elastic_energy(sim);
  const double l0 = angular_momentum(sim);
  double worst_drift = 0.0;
  for (int k = 1; k <= 100; ++k) {
    sim.advance_to(0.1 * k);
    const double e = validation::kinetic_energy(sim) + validation::elastic_energy(sim);
    worst_drift = std::max(worst_drift, std::abs(e - e0) / e0);
  }
  const auto& ps = sim.particles();
  const int32_t n = ps.size();
  Eigen::Vector2d c = Eigen::Vector2d::Zero(), c0 = Eigen::Vector2d::Zero();
  for (int32_t i = 0; i < n; ++i) c += Eigen::Vector2d(ps.x(0)[i], ps.x(1)[i]) / n, c0 += X[size_t(ps.ids()[i])].head<2>() / n;
  double dot = 0.0, cross = 0.0;
  for (int32_t i = 0; i < n; ++i) {
    const Eigen::Vector2d p = Eigen::Vector2d(ps.x(0)[i], ps.x(1)[i]) - c, q = X[size_t(ps.ids()[i])].head<2>() - c0;
    dot += q.dot(p), cross += q.x() * p.y() - q.y() * p.x();
  }
  const double angle = std::atan2(cross, dot);
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(angle).toRotationMatrix();
  double rms = 0.0;
  for (int32_t i = 0; i < n; ++i) {
    const Eigen::Vector2d p = Eigen::Vector2d(ps.x(0)[i], ps.x(1)[i]) - c, q = X[size_t(ps.ids()[i])].head<2>() - c0;
    rms += (p - R * q).squaredNorm() / n;
  }
  rms = std::sqrt(rms);
  const double l1 = angular_momentum(sim);
  // The centrifugal stretch raises the moment of inertia, so the square lags a rigid one: the angle is reported.
  std::printf("spinning square: %d particles, %lld steps, worst energy drift %.3f %%, angular momentum %.6g -> %.6g "
              "(%.2e relative), shape RMS %.2e m (%.3f d), angle after 10 turns %.4f rad\n", n,
              static_cast<long long>(sim.steps()), 100.0 * worst_drift, l0, l1, (l1 - l0) / l0, rms, rms / 0.02,
              angle);
  EXPECT_LT(worst_drift, 0.01);
  EXPECT_NEAR(l1, l0, 1e-9 * std::abs(l0));
  EXPECT_LT(rms, 0.1 * 0.02);
}

namespace {
// Kinetic energy of the motion relative to the body's rigid motion: KE - M |V|^2 / 2 - L^2 / (2 I) (2D, one body),
// about the positions at the middle of the last step, x - dt v / 2 (about which symplectic Euler's v is rigid).
double internal_kinetic_energy(const usph::core::Simulation& sim) {
  const auto& ps = sim.particles();
  const double* m = ps.channel(ps.mass).reals();
  const double h = 0.5 * sim.last_dt();
  auto x = [&](int a, int32_t i) { return ps.x(a)[i] - h * ps.v(a)[i]; };
  double M = 0.0, px = 0.0, py = 0.0, cx = 0.0, cy = 0.0, I = 0.0, l = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i)
    M += m[i], px += m[i] * ps.v(0)[i], py += m[i] * ps.v(1)[i], cx += m[i] * x(0, i), cy += m[i] * x(1, i);
  cx /= M, cy /= M;
  for (int32_t i = 0; i < ps.size(); ++i) {
    I += m[i] * (std::pow(x(0, i) - cx, 2) + std::pow(x(1, i) - cy, 2));
    l += m[i] * ((x(0, i) - cx) * ps.v(1)[i] - (x(1, i) - cy) * ps.v(0)[i]);
  }
  return validation::kinetic_energy(sim) - 0.5 * (px * px + py * py) / M - 0.5 * l * l / I;
}

double momentum_y(const usph::core::Simulation& sim) {
  const auto& ps = sim.particles();
  const double* m = ps.channel(ps.mass).reals();
  double p = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i) p += m[i] * ps.v(1)[i];
  return p;
}
}  // namespace

// `damping` acts on motion relative to the body's rigid motion: a spinning square thrown up under gravity keeps its
// fall (momentum y = p0 - M g t to 1e-9 of M g t) and its spin (angular momentum to 1e-9), while its vibration
// (the breathing the centrifugal stretch starts) decays: its kinetic energy after 1 s under a thousandth of its peak
// (measured: from 2.4e-3 J/m to round-off, 1e-12).
TEST(ElasticDamping, DampsVibrationButNotTheFallOrTheSpin) {
  auto run = validation::load(scenes + "elastic_damped_spin_fall.yaml", 0.02);
  auto& sim = *run->sim;
  sim.setup();
  const auto& ps = sim.particles();
  double M = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i) M += ps.channel(ps.mass).reals()[i];
  const double p0 = momentum_y(sim), l0 = angular_momentum(sim);
  double peak = 0.0;
  for (int k = 1; k <= 100; ++k) {
    sim.advance_to(0.01 * k);
    peak = std::max(peak, internal_kinetic_energy(sim));
  }
  const double end = internal_kinetic_energy(sim), p1 = momentum_y(sim), l1 = angular_momentum(sim);
  const double fall = M * 9.81 * sim.time();
  std::printf("damped spinning square: %lld steps, momentum y %.6g -> %.6g (expected %.6g, error %.2e of M g t), "
              "angular momentum %.6g -> %.6g (%.2e relative), vibration kinetic energy peak %.3e J/m, at 1 s %.3e\n",
              static_cast<long long>(sim.steps()), p0, p1, p0 - fall, (p1 - (p0 - fall)) / fall, l0, l1,
              (l1 - l0) / l0, peak, end);
  EXPECT_NEAR(p1, p0 - fall, 1e-9 * fall);
  EXPECT_NEAR(l1, l0, 1e-9 * std::abs(l0));
  EXPECT_GT(peak, 0.0);
  EXPECT_LT(std::abs(end), 1e-3 * peak);
}

// An elastic weight that rises after setup in a scene without neighbor lists: nothing is captured, and the plugin
// warns exactly once with the reason and the remedy.
TEST(ElasticTransitions, LateWeightWithoutNeighborListsWarnsOnceAndCapturesNothing) {
  auto run = validation::load(scenes + "elastic_late_weight.yaml", 0.01);
  auto& sim = *run->sim;
  std::vector<std::string> warnings;
  sim.set_log([&](int level, const std::string& m) {
    if (level == USPH_LOG_WARNING) warnings.push_back(m);
  });
  sim.setup();
  sim.advance_to(0.05);
  const auto& ps = sim.particles();
  const int32_t* state = ps.channel(*ps.find("elastic_state")).ints();
  int solid = 0;
  for (int32_t i = 0; i < ps.size(); ++i) solid += state[i] != 0;
  EXPECT_EQ(solid, 0);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("has no neighbor lists to capture a rest shape from (no behavior with a pair pass, such "
                             "as fluid or heat, is active on it)"),
            std::string::npos)
      << warnings[0];
}

// The same block with heat on it (so its set has neighbor lists): the rest shape is captured once the weight rises,
// mid-fall, and the capture adds no stress (von Mises below 1e-9 E on every particle), as the methods brief's
// re-solidify test asks.
TEST(ElasticTransitions, LateWeightWithNeighborListsCapturesAStressFreeShape) {
  auto run = validation::load(scenes + "elastic_late_weight_lists.yaml", 0.01);
  auto& sim = *run->sim;
  sim.setup();
  sim.advance_to(0.05);
  const auto& ps = sim.particles();
  const int32_t* state = ps.channel(*ps.find("elastic_state")).ints();
  const double* vm = validation::real_channel(sim, "elastic_von_mises");
  int solid = 0;
  double worst = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i) solid += state[i] == 1, worst = std::max(worst, vm[i]);
  std::printf("late capture: %d of %d particles solid, worst von Mises %.3e Pa\n", solid, ps.size(), worst);
  EXPECT_EQ(solid, ps.size());
  EXPECT_LT(worst, 1e-9 * 1e5);
}

// The contact behavior (the rigid plugin's contact law) gives an elastic body walls: a rubber block released 2 cm
// above a floor lands and rests on it. At 1.5 s its lowest particles sit within 0.1 d of touching (one spacing above
// the floor's top particles), no particle ever went below half a spacing above them, and the block is at rest.
TEST(ElasticContact, BlockDroppedOnAFloorRestsOnItWithTheContactBehavior) {
  auto run = validation::load(scenes + "elastic_block_on_floor.yaml", 0.01);
  auto& sim = *run->sim;
  sim.setup();
  const auto& ps = sim.particles();
  const int block = validation::set_index(sim, "block");
  const double floor_top = -0.005, d = 0.01;
  double deepest = INFINITY;
  auto lowest = [&]() {
    double y = INFINITY;
    for (int32_t i = 0; i < ps.size(); ++i)
      if (ps.sets()[i] == block) y = std::min(y, ps.x(1)[i]);
    return y;
  };
  for (int k = 1; k <= 150; ++k) {
    sim.advance_to(0.01 * k);
    deepest = std::min(deepest, lowest());
  }
  double speed = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i)
    if (ps.sets()[i] == block) speed = std::max(speed, std::hypot(ps.v(0)[i], ps.v(1)[i]));
  const double gap = lowest() - floor_top;
  std::printf("rubber block on a floor: %lld steps, lowest particle %.4f d above the floor's top particles at 1.5 s "
              "(touching: 1 d), deepest %.4f d, largest speed %.2e m/s\n", static_cast<long long>(sim.steps()),
              gap / d, (deepest - floor_top) / d, speed);
  EXPECT_NEAR(gap, d, 0.1 * d);
  EXPECT_GT(deepest - floor_top, 0.5 * d);
  EXPECT_LT(speed, 1e-3);
}

namespace {
// Bonds of set a's particles to particles of set b, and the distance between the two sets' centres of mass along x.
struct Parting {
  int crossing_bonds = 0;
  double separation = 0.0, worst_speed_change = 0.0;
};
Parting parting(const usph::core::Simulation& sim, double v0) {
  const auto& ps = sim.particles();
  const auto& bonds = ps.channel(*ps.find("elastic_bonds"));
  const int left = validation::set_index(sim, "left");
  const double* m = ps.channel(ps.mass).reals();
  Parting p;
  double M[2] = {0, 0}, X[2] = {0, 0};
  for (int32_t i = 0; i < ps.size(); ++i) {
    const int s = ps.sets()[i] == left ? 0 : 1;
    M[s] += m[i], X[s] += m[i] * ps.x(0)[i];
    p.worst_speed_change = std::max(p.worst_speed_change, std::hypot(ps.v(0)[i] - (s ? v0 : -v0), ps.v(1)[i]));
    for (int32_t e = bonds.offsets()[size_t(i)]; e < bonds.offsets()[size_t(i) + 1]; ++e)
      p.crossing_bonds += ps.sets()[bonds.ints()[e]] != ps.sets()[i];
  }
  p.separation = X[1] / M[1] - X[0] / M[0];
  return p;
}
}  // namespace

// Bonds form per elastic instance (ABI 1.6's set_instances): two touching rubber blocks thrown apart at 0.5 m/s each
// part freely when they are two instances (no bond crosses the seam, every velocity stays at +-0.5 m/s to 1e-9 m/s,
// the centres part by 1 m/s x 0.1 s) and stay one body when both sets use one instance (bonds cross the seam, and
// the centres part by the bar's stretch alone, about 1 cm, under a third of the free flight's 0.1 m).
TEST(ElasticTransitions, BondsFormWithinAnInstanceNotAcrossInstances) {
  const double v0 = 0.5, t = 0.1;
  for (const bool same : {false, true}) {
    auto run = validation::load(scenes + "elastic_two_blocks_parting.yaml", 0.01, [&](usph::host::SceneSpec& s) {
      if (same) s.sets[1].behaviors[0].name = "rubber";
    });
    auto& sim = *run->sim;
    sim.setup();
    const Parting start = parting(sim, v0);
    sim.advance_to(t);
    const Parting end = parting(sim, v0);
    std::printf("two blocks, %s: %d bonds across the seam at setup, %d at %.1f s; centres %.4f -> %.4f m apart "
                "(free flight: +%.3f m); largest velocity change %.2e m/s\n",
                same ? "one instance" : "two instances", start.crossing_bonds, end.crossing_bonds, t,
                start.separation, end.separation, 2 * v0 * t, end.worst_speed_change);
    if (same) {
      EXPECT_GT(start.crossing_bonds, 0);
      EXPECT_EQ(end.crossing_bonds, start.crossing_bonds);
      EXPECT_LT(end.separation - start.separation, 2 * v0 * t / 3);
    } else {
      EXPECT_EQ(start.crossing_bonds, 0);
      EXPECT_EQ(end.crossing_bonds, 0);
      EXPECT_LT(end.worst_speed_change, 1e-9);
      EXPECT_NEAR(end.separation - start.separation, 2 * v0 * sim.time(), 1e-9);
    }
  }
}

namespace {
// The drip's state, bond count and height (the scene has one drip particle).
struct Drip {
  int state = -1, bonds = -1;
  double y = 0.0;
};
Drip drip_of(const usph::core::Simulation& sim) {
  const auto& ps = sim.particles();
  const auto& bonds = ps.channel(*ps.find("elastic_bonds"));
  const int32_t* state = ps.channel(*ps.find("elastic_state")).ints();
  const int drip = validation::set_index(sim, "drip");
  for (int32_t i = 0; i < ps.size(); ++i)
    if (ps.sets()[i] == drip)
      return {state[i], int(bonds.offsets()[size_t(i) + 1] - bonds.offsets()[size_t(i)]), ps.x(1)[i]};
  return {};
}
}  // namespace

// A particle bonded only on one side carries no stress of its own; thrown into the body it touches more
// stress-carrying solid than it has bonds and fuses (captures afresh, stress of its own), and it never passes the
// block's top layer (y = 0.045 m). Before fusing, such a drip in the 3D candle swung through the body at 2 m/s.
TEST(ElasticTransitions, ADripWithoutStressThrownIntoTheBodyFusesWithIt) {
  auto run = validation::load(scenes + "elastic_drip_fuses.yaml", 0.01);
  auto& sim = *run->sim;
  sim.setup();
  const Drip start = drip_of(sim);
  double lowest = start.y;
  Drip fused;
  double fused_at = -1.0;
  for (int k = 1; k <= 100; ++k) {
    sim.advance_to(k * 1e-3);
    const Drip now = drip_of(sim);
    lowest = std::min(lowest, now.y);
    if (fused_at < 0.0 && now.state == 1) fused = now, fused_at = sim.time();
  }
  const Drip end = drip_of(sim);
  std::printf("drip: state %d with %d bonds at setup; fused at %.3f s with %d bonds; at 0.1 s state %d, %d bonds; "
              "lowest y %.4f m\n", start.state, start.bonds, fused_at, fused.bonds, end.state, end.bonds, lowest);
  EXPECT_EQ(start.state, 2);
  EXPECT_EQ(start.bonds, 10);
  EXPECT_GT(fused_at, 0.0) << "the drip fuses with the block";
  EXPECT_GT(fused.bonds, start.bonds);
  EXPECT_EQ(end.state, 1);
  EXPECT_GT(lowest, 0.045);
}
