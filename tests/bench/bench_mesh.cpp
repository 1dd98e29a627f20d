// Meshing cost against simulation cost: runs a 3D dam break scene to its first output frame (timing the
// simulation of that 1/fps frame), then meshes the fluid at that frame with the scene's mesh options (default
// radius 1 d, voxel 0.5 d, smoothing 1). Prints particles, steps, both wall times, ms per 100k particles and the
// ratio mesh / frame. Figures only; it asserts nothing about time.
// Usage: bench_mesh [SCENE] [--set NAME] [--repeat N]   (default examples/scenes/dambreak3d.yaml, set column)
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "particle_surface.hpp"
#include "plugin_loader.hpp"
#include "scene.hpp"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene_file = std::string(USPH_SOURCE_DIR) + "/examples/scenes/dambreak3d.yaml", set_name = "column";
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--set") && i + 1 < argc) set_name = argv[++i];
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else scene_file = argv[i];
  }
  usph::host::PluginLoader loader;
  loader.add_search_dir(USPH_PLUGIN_DIR);
  usph::host::SceneSpec scene = usph::host::parse_scene(scene_file);
  usph::host::resolve_scene(scene, loader);
  auto sim = usph::host::build_simulation(scene);
  sim->setup();
  const auto t0 = std::chrono::steady_clock::now();
  sim->advance_to(1.0 / scene.fps);
  const double frame_s = seconds_since(t0);
  int set = -1;
  for (size_t s = 0; s < sim->sets().size(); ++s)
    if (sim->sets()[s].name == set_name) set = int(s);
  if (set < 0) {
    std::fprintf(stderr, "bench_mesh: the scene has no set '%s'\n", set_name.c_str());
    return 1;
  }
  const auto& ps = sim->particles();
  std::vector<std::array<double, 3>> centres;
  for (int32_t i = 0; i < ps.size(); ++i)
    if (ps.sets()[i] == set) centres.push_back({ps.x(0)[i], ps.x(1)[i], ps.x(2)[i]});
  usph::mesh::SurfaceOptions o;
  o.spacing = scene.spacing;
  o.radius = scene.mesh.radius, o.voxel = scene.mesh.voxel, o.smoothing = scene.mesh.smoothing;
  // The once-per-options calibration is not a per-frame cost.
  const auto c0 = std::chrono::steady_clock::now();
  const double offset = usph::mesh::closing_offset_in_spacings(o);
  const double calibration_s = seconds_since(c0);
  double best = 1e300;
  size_t triangles = 0;
  for (int r = 0; r < repeat; ++r) {
    const auto m0 = std::chrono::steady_clock::now();
    const usph::mesh::ParticleSurface surface(centres, o);
    best = std::min(best, seconds_since(m0));
    triangles = surface.mesh().triangles.size();
  }
  std::printf("scene %s, set %s: %zu particles, %lld steps in the first frame (1/%g s)\n", scene_file.c_str(),
              set_name.c_str(), centres.size(), (long long)sim->steps(), scene.fps);
  std::printf("simulate one frame: %.1f ms; mesh it (best of %d): %.1f ms, %zu triangles, %.1f ms per 100k particles; "
              "mesh / frame = %.3f\n",
              1e3 * frame_s, repeat, 1e3 * best, triangles, 1e8 * best / double(centres.size()), best / frame_s);
  std::printf("closing offset %.3f d (radius %g d, voxel %g d, smoothing %d), calibrated once in %.1f ms\n", offset,
              o.radius, o.voxel, o.smoothing, 1e3 * calibration_s);
  return 0;
}
