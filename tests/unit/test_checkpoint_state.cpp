// Simulation::save_state / restore: a run restored from its bytes mid-way continues bit for bit as the original,
// instance state (ABI 1.3 save_state / load_state) included; bytes of another scene or damaged bytes are refused
// naming what differs; the SDK's StateReader checks every length.
#include <gtest/gtest.h>

#include <cstring>

#include "toy_behaviors.hpp"
#include "usph/core/simulation.hpp"
#include "usph/state.hpp"

using namespace usph::core;

namespace {

// A behavior whose instance counts the steps it has seen (its end-stage hook) and pushes particles by that count,
// so a restored run that lost the count would move differently.
struct Counter {
  int64_t steps = 0;
  void save(usph::sdk::StateWriter& w) const { w.put(steps); }
  void load(usph::sdk::StateReader& r) { steps = r.get<int64_t>("the step count"); }
};
usph_status count_step(const usph_pass_context* c, uint32_t) {
  ++static_cast<Counter*>(c->instance)->steps;
  return USPH_OK;
}
usph_status push(const usph_pass_context* c) {
  const double k = 1e-3 * double(static_cast<const Counter*>(c->instance)->steps);
  for (int32_t i = c->begin; i < c->end; ++i) c->acceleration[0][i] += k;
  return USPH_OK;
}
constexpr usph_pass_desc counter_passes[] = {usph::sdk::pass("push", USPH_PASS_PARTICLE, USPH_STAGE_FORCES, &push)};
constexpr usph_property_desc no_props[] = {usph::sdk::real_property("unused", "unused", "1", 0.0, 0.0, 1.0)};
usph_behavior_desc make_counter(bool saves) {
  usph_behavior_desc d = usph::sdk::behavior("counter", "1", "counts steps", no_props, counter_passes);
  d.hook_stages = 1u << USPH_STAGE_END;
  d.stage_hook = &count_step;
  d.create = &usph::sdk::create_state<Counter>;
  d.destroy = &usph::sdk::destroy_state<Counter>;
  if (saves) {
    d.save_state = &usph::sdk::save_state<Counter>;
    d.load_state = &usph::sdk::load_state<Counter>;
  }
  return d;
}
const usph_behavior_desc counter = make_counter(true);
const usph_behavior_desc counter_unsaved = make_counter(false);

std::unique_ptr<Simulation> block(int side, const usph_behavior_desc* extra = &counter) {
  SimulationSettings s;
  s.dimensions = 3;
  s.spacing = 0.1;
  s.max_dt = 1e-3;
  auto sim = std::make_unique<Simulation>(s);
  const int set = sim->add_set("water", false);
  const int f = sim->add_behavior(&toy::fluid, "toy");
  sim->use(set, sim->add_instance("fluid", f, {{1000.0, 0, 0}, {1000.0, 0, 0}}));
  const int g = sim->add_behavior(&toy::accel, "toy");
  sim->use(set, sim->add_instance("gravity", g, {{0.0, -9.81, 0.0}}));
  const int c = sim->add_behavior(extra, "toy");
  sim->use(set, sim->add_instance("counter", c, {{0.0, 0, 0}}));
  std::vector<std::array<double, 3>> xs;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      for (int k = 0; k < side; ++k) xs.push_back({0.1 * i + 0.01 * j, 0.1 * j, 0.1 * k});
  sim->add_particles(set, xs);
  return sim;
}

std::vector<double> positions(const Simulation& sim) {
  std::vector<double> out;
  for (int a = 0; a < 3; ++a) out.insert(out.end(), sim.particles().x(a), sim.particles().x(a) + sim.particles().size());
  return out;
}

}  // namespace

TEST(CheckpointState, RestoredRunContinuesBitForBit) {
  auto original = block(4);
  original->setup();
  original->advance_to(0.05);
  const std::string bytes = original->save_state();
  original->advance_to(0.1);

  auto resumed = block(4);
  resumed->restore(bytes);
  EXPECT_EQ(resumed->time(), 0.05);
  resumed->advance_to(0.1);
  EXPECT_EQ(resumed->steps(), original->steps());
  EXPECT_EQ(resumed->last_dt(), original->last_dt());
  EXPECT_TRUE(positions(*resumed) == positions(*original)) << "positions differ after the resume";
  EXPECT_EQ(resumed->save_state().size(), original->save_state().size());
}

TEST(CheckpointState, InstanceStateMattersAndIsCarried) {
  // Without its saved count the pushed particles end elsewhere: the test above would catch a lost state.
  auto original = block(3, &counter_unsaved);
  original->setup();
  original->advance_to(0.05);
  const std::string bytes = original->save_state();
  original->advance_to(0.1);
  auto resumed = block(3, &counter_unsaved);
  resumed->restore(bytes);
  resumed->advance_to(0.1);
  EXPECT_FALSE(positions(*resumed) == positions(*original));
  EXPECT_EQ(resumed->unsaved_instances(), "counter (toy)");
  EXPECT_EQ(block(3)->unsaved_instances(), "");
}

TEST(CheckpointState, AnotherParticleCountIsRefusedByName) {
  auto original = block(2);
  original->setup();
  original->advance_to(0.01);
  auto other = block(3);
  try {
    other->restore(original->save_state());
    FAIL() << "restored 8 particles into a scene of 27";
  } catch (const SetupError& e) {
    EXPECT_STREQ(e.what(), "the checkpoint does not fit this scene: it holds 8 particles, the scene 27");
  }
}

TEST(CheckpointState, TruncatedBytesAreRefusedWithWhereTheyEnd) {
  auto original = block(2);
  original->setup();
  const std::string bytes = original->save_state();
  auto other = block(2);
  try {
    other->restore(std::string_view(bytes).substr(0, 40));
    FAIL() << "restored from 40 bytes";
  } catch (const SetupError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("the checkpoint's simulation state is damaged: state ends at byte 40: ", 0), 0u)
        << e.what();
  }
}

TEST(CheckpointState, ReaderChecksEveryLength) {
  usph::sdk::StateWriter w;
  w.put(int32_t(7));
  w.put_vector(std::vector<double>{1.0, 2.0});
  w.put_string("abc");
  const std::string b = w.bytes();
  usph::sdk::StateReader r(b.data(), b.size());
  EXPECT_EQ(r.get<int32_t>(), 7);
  EXPECT_EQ(r.get_vector<double>(), (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(r.get_string(), "abc");
  EXPECT_NO_THROW(r.expect_end());
  // A vector whose count claims more than is left is refused before anything is allocated.
  std::string huge = b;
  const uint64_t lie = uint64_t(1) << 60;
  std::memcpy(huge.data() + 4, &lie, 8);
  usph::sdk::StateReader h(huge.data(), huge.size());
  h.get<int32_t>();
  try {
    h.get_vector<double>("the test vector");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), ("state ends at byte " + std::to_string(b.size()) +
                            ": 9223372036854775808 bytes needed at byte 12 for the test vector").c_str());
  }
}
