// Blending overhead (issue 14, mark 5): examples/scenes/water_to_honey.yaml with both fluid instances active at
// once (weights 0.5 and 0.5, merged by the host into one pass call of the fluid plugin) against water alone (the
// honey instance removed), at the scene's spacing. Prints particles, steps and microseconds per particle-step of
// each, and their ratio, for several interleaved repeats; asserts nothing about time.
// Usage: bench_blending [--steps K] [--repeats R]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "allocator_policy.hpp"
#include "plugin_loader.hpp"
#include "scene.hpp"

namespace {

double micros_per_particle_step(bool blended, int steps) {
  usph::host::PluginLoader loader;
  loader.add_search_dir(USPH_PLUGIN_DIR);
  usph::host::SceneSpec scene = usph::host::parse_scene(std::string(USPH_SOURCE_DIR) + "/examples/scenes/water_to_honey.yaml");
  for (auto& set : scene.sets) {
    std::vector<usph::host::BehaviorUse> kept;
    for (auto use : set.behaviors) {
      if (use.name == "water" || use.name == "honey") {
        if (!blended && use.name == "honey") continue;
        use.track.reset();
        use.weight = blended ? 0.5 : 1.0;
      }
      kept.push_back(use);
    }
    set.behaviors = kept;
  }
  usph::host::resolve_scene(scene, loader);
  auto sim = usph::host::build_simulation(scene);
  sim->setup();
  sim->advance_to(0.01);  // warm up
  const double t0 = sim->stepping_seconds();
  const int64_t s0 = sim->steps();
  while (sim->steps() - s0 < steps) sim->advance_to(sim->time() + sim->last_dt());
  const double per_step = (sim->stepping_seconds() - t0) / double(sim->steps() - s0);
  return 1e6 * per_step / sim->particles().size();
}

}  // namespace

int main(int argc, char** argv) {
  usph::host::return_large_blocks_to_the_system();  // as usph does
  int steps = 200, repeats = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--steps") steps = std::atoi(argv[i + 1]);
    else if (a == "--repeats") repeats = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: bench_blending [--steps K] [--repeats R]\n");
      return 2;
    }
  }
  std::printf("water_to_honey.yaml, %d steps each: us per particle-step, water alone vs water + honey at 0.5 each\n", steps);
  std::printf("%7s %12s %14s %8s\n", "repeat", "water", "water+honey", "ratio");
  for (int r = 0; r < repeats; ++r) {
    const double alone = micros_per_particle_step(false, steps), both = micros_per_particle_step(true, steps);
    std::printf("%7d %12.4f %14.4f %8.3f\n", r + 1, alone, both, both / alone);
  }
  return 0;
}
