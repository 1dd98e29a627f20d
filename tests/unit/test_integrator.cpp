// Integrator: free fall within symplectic Euler's own error, exact landing on frame times, dt floor diagnostic.
#include <gtest/gtest.h>

#include <cmath>

#include "toy_behaviors.hpp"
#include "usph/core/simulation.hpp"

using namespace usph::core;

namespace {

std::unique_ptr<Simulation> free_fall(double max_dt, std::array<double, 3> v0) {
  SimulationSettings s;
  s.dimensions = 3;
  s.spacing = 1.0;  // large h keeps the CFL and force limits above max_dt
  s.max_dt = max_dt;
  auto sim = std::make_unique<Simulation>(s);
  const int set = sim->add_set("stone", false);
  const int acc = sim->add_behavior(&toy::accel, "toy");
  sim->use(set, sim->add_instance("gravity", acc, {{0.0, -9.81, 0.0}}));
  sim->add_particles(set, {{0.0, 10.0, 0.0}}, v0);
  sim->setup();
  return sim;
}

usph_status tiny_dt(const usph_pass_context*, usph_real* dt) {
  *dt = 1e-12;
  return USPH_OK;
}

}  // namespace

TEST(Integrator, FreeFallMatchesSymplecticEulerErrorBound) {
  const double dt = 0.01, g = -9.81;
  const std::array<double, 3> v0{0.3, 2.0, -0.1};
  auto sim = free_fall(dt, v0);
  for (int frame = 1; frame <= 10; ++frame) {
    const double t = 0.1 * frame;
    sim->advance_to(t);
    ASSERT_EQ(sim->time(), t);
    const double exact_y = 10.0 + v0[1] * t + 0.5 * g * t * t;
    const double err = sim->particles().x(1)[0] - exact_y;
    // x_n = x0 + v0 t + g t^2/2 + g t dt/2 for v-then-x Euler with constant dt.
    EXPECT_NEAR(err, 0.5 * g * t * dt, 1e-9) << "t = " << t;
    EXPECT_LE(std::abs(err), 0.5 * std::abs(g) * t * dt + 1e-12);
    EXPECT_NEAR(sim->particles().v(1)[0], v0[1] + g * t, 1e-12);
    EXPECT_NEAR(sim->particles().x(0)[0], v0[0] * t, 1e-12);
    EXPECT_NEAR(sim->particles().x(2)[0], v0[2] * t, 1e-12);
  }
  EXPECT_EQ(sim->steps(), 100);
}

TEST(Integrator, StepsEvenlyToLandExactlyOnFrameTimes) {
  auto sim = free_fall(0.03, {0, 0, 0});
  sim->advance_to(0.1);
  EXPECT_EQ(sim->time(), 0.1);
  EXPECT_EQ(sim->steps(), 4);  // 0.1 / ceil(0.1 / 0.03) = 0.025 per step
  EXPECT_NEAR(sim->last_dt(), 0.025, 1e-15);
}

TEST(Integrator, StopsWithDiagnosticBelowTheDtFloor) {
  static usph_behavior_desc stiff = toy::accel;
  stiff.id = "stiff";
  stiff.max_dt = &tiny_dt;
  SimulationSettings s;
  s.dimensions = 2;
  s.spacing = 0.1;
  s.min_dt = 1e-9;
  Simulation sim(s);
  const int set = sim.add_set("blob", false);
  sim.use(set, sim.add_instance("hard", sim.add_behavior(&stiff, "test"), {{0, -1, 0}}));
  sim.add_particles(set, {{0, 0, 0}});
  sim.setup();
  try {
    sim.advance_to(0.1);
    FAIL() << "expected a stop";
  } catch (const SimulationError& e) {
    EXPECT_STREQ(e.what(),
                 "simulation stopped at t = 0 s (step 0): time step 1e-12 s (limited by behavior max_dt) is below "
                 "min_dt 1e-09 s");
  }
}

// A pinned particle keeps its position and zero velocity under gravity (and whatever velocity it was given), while
// an unpinned one of the same set falls with its own initial velocity.
TEST(Integrator, PinnedParticleStaysWhileItsNeighborFalls) {
  SimulationSettings s;
  s.dimensions = 3;
  s.spacing = 1.0;
  s.max_dt = 0.01;
  Simulation sim(s);
  const int set = sim.add_set("clamped", false);
  const int acc = sim.add_behavior(&toy::accel, "toy");
  sim.use(set, sim.add_instance("gravity", acc, {{0.0, -9.81, 0.0}}));
  sim.add_particles(set, {{0.0, 10.0, 0.0}, {5.0, 10.0, 0.0}}, {{1.0, 2.0, 3.0}, {0.5, 0.0, 0.0}}, {1, 0});
  sim.setup();
  sim.advance_to(0.5);
  const ParticleStore& ps = sim.particles();
  for (int32_t i = 0; i < 2; ++i) {
    const bool pinned = ps.pins()[i] != 0;
    const double x0 = pinned ? 0.0 : 5.0;
    EXPECT_EQ(pinned, ps.ids()[i] == 0);
    if (pinned) {
      EXPECT_EQ(ps.x(0)[i], x0);
      EXPECT_EQ(ps.x(1)[i], 10.0);
      EXPECT_EQ(ps.v(0)[i], 0.0);
      EXPECT_EQ(ps.v(1)[i], 0.0);
      EXPECT_EQ(ps.v(2)[i], 0.0);
    } else {
      EXPECT_NEAR(ps.x(0)[i], x0 + 0.5 * 0.5, 1e-12);
      EXPECT_NEAR(ps.v(1)[i], -9.81 * 0.5, 1e-12);
    }
  }
}

namespace {
// A solver's position correction in the integrate stage (as DFSPH's x += dt^2 a_p): dx along x each step.
void nudge(const usph_pass_context& c) {
  for (int32_t i = c.begin; i < c.end; ++i) c.position[0][i] += usph::sdk::property(c, 0, i, 0);
}
constexpr usph_property_desc nudge_props[] = {usph::sdk::real_property("dx", "shift per step", "m", 0.07, 0.0, 1.0)};
constexpr usph_pass_desc nudge_passes[] = {
    usph::sdk::pass("nudge", USPH_PASS_PARTICLE, USPH_STAGE_INTEGRATE, &usph::sdk::kernel<&nudge>)};
constexpr usph_behavior_desc nudger = usph::sdk::behavior("toy_nudge", "1", "moves particles in the integrate stage",
                                                          nudge_props, nudge_passes);
}  // namespace

// The grid's cells across a periodic face assume positions inside the period; a particle an integrate-stage
// correction carried past the face must be wrapped back, or it loses its neighbors across the face.
TEST(Integrator, PositionsMovedByIntegrateHooksAreWrappedIntoThePeriod) {
  SimulationSettings s;
  s.dimensions = 2;
  s.spacing = 0.1;
  s.max_dt = 0.01;
  s.period_min = {0.0, 0.0, 0.0};
  s.period_length = {1.0, 1.0, 0.0};
  Simulation sim(s);
  const int set = sim.add_set("drifting", false);
  sim.use(set, sim.add_instance("nudge", sim.add_behavior(&nudger, "toy"), {{0.07}}));
  sim.add_particles(set, {{0.9, 0.5, 0.0}}, {0.0, 0.0, 0.0});
  sim.setup();
  sim.advance_to(0.02);
  ASSERT_EQ(sim.steps(), 2);
  EXPECT_NEAR(sim.particles().x(0)[0], 0.04, 1e-12);  // 0.9 + 2 x 0.07 = 1.04, wrapped into [0, 1)
}
