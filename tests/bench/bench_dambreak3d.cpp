// Speed benchmark: the 3D dam break (a water cube in a tank 4 x 3 x 1.5 cube sides, one boundary layer) at
// several sizes and thread counts. Prints particles, steps, seconds per step, microseconds per fluid particle
// per step, and ns per particle-neighbor interaction per core for the density and force passes:
//   ns = pass wall time x threads / (steps x fluid particles x mean neighbors);
// then the neighbor stage's share of the step and its parts (key sort, store permutation, list build), and the
// peak resident set per fluid particle of that row's run: the kernel's high-water mark is reset before each row
// (/proc/self/clear_refs); where it cannot be, the process's peak so far, and the header says so.
// Usage: bench_dambreak3d [--sizes 30000,100000,300000] [--steps 30] [--threads 1,2]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <malloc.h>
#include <sys/resource.h>

#include <tbb/global_control.h>

#include "allocator_policy.hpp"
#include "plugin_loader.hpp"
#include "scene.hpp"

namespace {

// Resets the kernel's peak resident set to the current one (Linux 4.0+), after handing freed heap back, so a row's
// peak is its own run's and not an earlier, larger row's or its leftovers. False where that is refused.
bool reset_peak() {
  malloc_trim(0);
  std::FILE* f = std::fopen("/proc/self/clear_refs", "w");
  if (!f) return false;
  const bool ok = std::fputs("5", f) >= 0;
  return std::fclose(f) == 0 && ok;
}

// The peak resident set in bytes: VmHWM (which reset_peak resets), else getrusage's process-long peak.
double peak_bytes() {
  if (std::FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    double kb = -1.0;
    while (std::fgets(line, sizeof line, f))
      if (std::sscanf(line, "VmHWM: %lf kB", &kb) == 1) break;
    std::fclose(f);
    if (kb >= 0.0) return kb * 1024.0;
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) * 1024.0;  // Linux: kilobytes
}

std::vector<double> parse_list(const char* s) {
  std::vector<double> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(std::stod(item));
  return out;
}

void run(usph::host::PluginLoader& loader, int fluid_target, int steps, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
  const double d = 0.02;
  const int n = int(std::lround(std::cbrt(double(fluid_target))));
  const double L = n * d;
  usph::core::SimulationSettings s;
  s.dimensions = 3;
  s.spacing = d;
  s.max_dt = 1e-3;
  usph::core::Simulation sim(s);
  const auto* gravity = loader.find("gravity");
  const auto* fluid = loader.find("fluid");
  const int g = sim.add_behavior(&gravity->desc, gravity->file.string());
  const int f = sim.add_behavior(&fluid->desc, fluid->file.string());
  std::vector<std::array<double, 3>> fluid_values;
  for (uint32_t k = 0; k < fluid->desc.property_count; ++k) {
    const auto& p = fluid->desc.properties[k];
    fluid_values.push_back({(p.flags & USPH_PROP_DERIVED) ? std::nan("") : p.default_value[0], 0, 0});
    if (std::string(p.name) == "viscosity") fluid_values.back()[0] = 0.01;
  }
  const int cube = sim.add_set("cube", false), tank = sim.add_set("tank", true);
  sim.use(cube, sim.add_instance("gravity", g, {{0, -9.81, 0}}));
  sim.use(cube, sim.add_instance("water", f, fluid_values));
  const double scale = L / 0.98;
  usph::host::ShapeSpec box;
  box.min = {0.05 * scale, 0.05 * scale, 0.26 * scale};
  box.max = {box.min[0] + L, box.min[1] + L, box.min[2] + L};
  sim.add_particles(cube, usph::host::sample_shape(box, 3, d));
  usph::host::ShapeSpec walls;
  walls.min = {0, 0, 0};
  walls.max = {4 * scale, 3 * scale, 1.5 * scale};
  walls.hollow = true;
  walls.layers = 1;
  sim.add_particles(tank, usph::host::sample_shape(walls, 3, d));
  sim.setup();
  // Warm up (first sort from the canonical order, caches), then time whole steps.
  sim.advance_to(3e-4);
  const double t_stage0 = sim.stepping_seconds(), t_n0 = sim.neighbor_seconds();
  const auto parts0 = sim.neighbor_parts();
  const double t_d0 = sim.stage_seconds(USPH_STAGE_DENSITY), t_f0 = sim.stage_seconds(USPH_STAGE_FORCES);
  const int64_t s0 = sim.steps();
  while (sim.steps() - s0 < steps) sim.advance_to(sim.time() + sim.last_dt());
  const double k = double(sim.steps() - s0);
  const double step_s = (sim.stepping_seconds() - t_stage0) / k;
  const int32_t fluid_n = sim.sets()[size_t(cube)].count;
  const double nb = sim.mean_neighbors();
  const double interactions = double(fluid_n) * nb;
  const double ns_density = 1e9 * (sim.stage_seconds(USPH_STAGE_DENSITY) - t_d0) / k * threads / interactions;
  const double ns_forces = 1e9 * (sim.stage_seconds(USPH_STAGE_FORCES) - t_f0) / k * threads / interactions;
  const double neighbor_share = (sim.neighbor_seconds() - t_n0) / k / step_s;
  const auto& parts = sim.neighbor_parts();
  // Shares of the step: the neighbor stage's key sort, permutation of the store and list build.
  const double sort_share = (parts.sort - parts0.sort) / k / step_s, perm_share = (parts.permute - parts0.permute) / k / step_s;
  const double list_share = (parts.lists - parts0.lists) / k / step_s;
  const double peak = peak_bytes();
  std::printf("%8d %9d %7d %5.0f %10.4f %10.3f %6.1f %10.2f %10.2f %8.0f %% %5.0f %% %5.0f %% %5.0f %% %8.0f\n", fluid_n,
              sim.particles().size(), threads, k, step_s, 1e6 * step_s / fluid_n, nb, ns_density, ns_forces,
              100 * neighbor_share, 100 * sort_share, 100 * perm_share, 100 * list_share, peak / fluid_n);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  usph::host::return_large_blocks_to_the_system();  // as usph does
  std::vector<double> sizes{30000, 100000, 300000}, threads{1, 2};
  int steps = 30;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--sizes") sizes = parse_list(argv[i + 1]);
    else if (a == "--steps") steps = std::atoi(argv[i + 1]);
    else if (a == "--threads") threads = parse_list(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: bench_dambreak3d [--sizes N,N,...] [--steps K] [--threads T,T,...]\n");
      return 2;
    }
  }
  usph::host::PluginLoader loader;
  loader.add_search_dir(USPH_PLUGIN_DIR);
  const auto candidates = loader.discover();
  for (const char* id : {"gravity", "fluid"})
    if (auto r = loader.load_behavior(id, candidates); !r.ok()) {
      std::fprintf(stderr, "bench: %s\n", r.message.c_str());
      return 1;
    }
  std::printf("3D dam break, WCSPH (usph fluid), d = 0.02 m, cubic spline H = 0.04 m, viscosity 0.01 m^2/s\n");
  std::printf("%8s %9s %7s %5s %10s %10s %6s %10s %10s %9s %7s %7s %7s %8s\n", "fluid", "particles", "threads", "steps",
              "s/step", "us/fl/step", "nbrs", "ns/int den", "ns/int frc", "nbr share", "sort", "permute", "lists",
              "peak B/fl");
  bool own_peaks = true;
  for (double n : sizes)
    for (double t : threads) {
      own_peaks = reset_peak() && own_peaks;
      run(loader, int(n), steps, int(t));
    }
  if (!own_peaks)
    std::printf("(the peak could not be reset between rows: each row's peak is the process's so far)\n");
  return 0;
}
