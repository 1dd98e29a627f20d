// libFuzzer harness: any bytes as a checkpoint's simulation state (Simulation::restore) and as its output state
// (FrameWriter::restore_state), past the file's hash check that normally stops damaged bytes first. restore() must
// either succeed or throw SetupError / PluginError (a damaged or foreign state, named); restore_state() must
// either succeed or throw std::runtime_error. Anything else, a crash, a sanitizer report or a huge allocation is
// a finding. Seeds: valid states of the harness's own small simulation at several times, written by
// LLVMFuzzerInitialize into the folder USPH_FUZZ_CORPUS names (the CTest sets it to the corpus folder).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "../unit/toy_behaviors.hpp"
#include "output.hpp"
#include "usph/core/simulation.hpp"
#include "usph/state.hpp"

namespace {

// Instance state through ABI 1.3, so the fuzzer reaches a behavior's load_state too.
struct Memory {
  std::vector<double> values{1.0, 2.0, 3.0};
  void save(usph::sdk::StateWriter& w) const { w.put_vector(values); }
  void load(usph::sdk::StateReader& r) { values = r.get_vector<double>("the values"); }
};
void nothing(const usph_pass_context&) {}
usph_behavior_desc make_memory() {
  static constexpr usph_property_desc props[] = {usph::sdk::real_property("unused", "unused", "1", 0.0, 0.0, 1.0)};
  static constexpr usph_pass_desc passes[] = {
      usph::sdk::pass("nothing", USPH_PASS_PARTICLE, USPH_STAGE_END, &usph::sdk::kernel<&nothing>)};
  usph_behavior_desc d = usph::sdk::behavior("memory", "1", "keeps bytes", props, passes);
  d.create = &usph::sdk::create_state<Memory>;
  d.destroy = &usph::sdk::destroy_state<Memory>;
  d.save_state = &usph::sdk::save_state<Memory>;
  d.load_state = &usph::sdk::load_state<Memory>;
  return d;
}
const usph_behavior_desc memory = make_memory();

std::unique_ptr<usph::core::Simulation> small_simulation() {
  usph::core::SimulationSettings s;
  s.dimensions = 2;
  s.spacing = 0.1;
  s.max_dt = 1e-3;
  // A restored state of wild speeds stops the step at once instead of taking millions of CFL-sized ones.
  s.max_speed = 100.0;
  auto sim = std::make_unique<usph::core::Simulation>(s);
  const int set = sim->add_set("water", false);
  sim->use(set, sim->add_instance("fluid", sim->add_behavior(&toy::fluid, "toy"), {{1000.0, 0, 0}, {1000.0, 0, 0}}));
  sim->use(set, sim->add_instance("gravity", sim->add_behavior(&toy::accel, "toy"), {{0.0, -9.81, 0.0}}));
  sim->use(set, sim->add_instance("memory", sim->add_behavior(&memory, "toy"), {{0.0, 0, 0}}));
  std::vector<std::array<double, 3>> xs;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) xs.push_back({0.1 * i, 0.1 * j, 0.0});
  sim->add_particles(set, xs);
  return sim;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("USPH_FUZZ_CORPUS");
  if (!dir) return 0;
  auto sim = small_simulation();
  sim->setup();
  for (int k = 0; k < 3; ++k) {
    sim->advance_to(0.01 * k);
    std::ofstream(std::filesystem::path(dir) / ("state_" + std::to_string(k)), std::ios::binary) << sim->save_state();
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    auto sim = small_simulation();
    sim->restore(bytes);
    // A step or a few of whatever was restored: the neighbor grid, every stage and the integrator on it.
    sim->advance_to(sim->time() + 1e-5);
  } catch (const usph::core::SetupError&) {
  } catch (const usph::core::SimulationError&) {
    // PluginError (a load_state that refused) or a stopped step on a restored state that makes no sense.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "restore threw something other than a SetupError or PluginError: %s\n", e.what());
    std::abort();
  }
  try {
    usph::host::FrameWriter writer(std::filesystem::temp_directory_path() / "usph-fuzz-restore", false);
    writer.restore_state(bytes);
  } catch (const std::runtime_error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "restore_state threw something other than std::runtime_error: %s\n", e.what());
    std::abort();
  }
  return 0;
}
