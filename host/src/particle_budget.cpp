// The particle and memory budget of a scene, from its shapes alone: counted before anything is sampled, so a
// spacing typo that asks for 10^12 particles is refused at once instead of allocating until the machine gives up.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "scene.hpp"
#include "usph/core/neighbor_grid.hpp"

namespace usph::host {

namespace {

// Lattice points lo + (i + 1/2) d inside [lo, hi] along one axis (the tolerance keeps exact fits), as sample_shape.
double axis_points(double lo, double hi, double d) { return std::max(0.0, std::floor((hi - lo) / d + 1e-9)); }

std::string bytes_text(double b) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB"};
  int u = 0;
  while (b >= 1000.0 && u < 5) b /= 1000.0, ++u;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3g %s", b, units[u]);
  return buf;
}

std::string number_text(double v, const char* format = "%.4g") {
  char buf[48];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

double machine_memory() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? double(pages) * double(page) : 0.0;
}

}  // namespace

double shape_particle_bound(const ShapeSpec& sh, int dims, double d) {
  if (sh.kind == ShapeSpec::Kind::sheet || sh.kind == ShapeSpec::Kind::tube) return sheet_particle_bound(sh, dims, d);
  double full = 1.0, inner = 1.0;
  for (int a = 0; a < dims; ++a) {
    const size_t k = size_t(a);
    if (sh.kind == ShapeSpec::Kind::sphere) {
      full *= axis_points(sh.center[k] - sh.radius, sh.center[k] + sh.radius, d);
      continue;
    }
    const double pad = sh.hollow ? sh.layers * d : 0.0;
    full *= axis_points(sh.min[k] - pad, sh.max[k] + pad, d);
    // The hollow box's interior points (those strictly inside on every axis) are not sampled.
    inner *= std::max(0.0, axis_points(sh.min[k] - pad, sh.max[k] + pad, d) - 2.0 * sh.layers);
  }
  return sh.kind == ShapeSpec::Kind::box && sh.hollow ? std::max(0.0, full - inner) : full;
}

std::string particle_budget(const SceneSpec& scene) {
  std::string out;
  double total = 0.0;
  for (const auto& set : scene.sets) {
    const double n = set_particle_bound(scene, set);
    total += n;
    out += (out.empty() ? "" : ", ") + set.name + " " + number_text(n, "%.0f");
  }
  return out + "; memory about " + bytes_text(total * bytes_per_particle_estimate) + " (about " +
         std::to_string(int(bytes_per_particle_estimate)) + " B per particle)";
}

void check_particle_budget(const SceneSpec& scene) {
  std::vector<double> counts;
  double total = 0.0;
  size_t largest = 0;
  for (size_t k = 0; k < scene.sets.size(); ++k) {
    counts.push_back(set_particle_bound(scene, scene.sets[k]));
    total += counts.back();
    if (counts.back() > counts[largest]) largest = k;
  }
  const SetSpec& big = scene.sets[largest];
  const std::string at = scene.file.string() + ":" + std::to_string(big.shape.pos.line) + ":" +
                         std::to_string(big.shape.pos.column) + ": error: ";
  const std::string what = "set '" + big.name + "' would hold " + number_text(counts[largest]) +
                           " particles at particle_spacing " + number_text(scene.spacing, "%g") + " m (the scene " +
                           number_text(total) + ", about " + bytes_text(total * bytes_per_particle_estimate) +
                           " at about " + std::to_string(int(bytes_per_particle_estimate)) + " B per particle)";
  if (scene.max_particles > 0.0 && total > scene.max_particles)
    throw SceneError(at + what + ", more than the scene's max_particles " + number_text(scene.max_particles, "%.0f") +
                     "; raise particle_spacing or max_particles");
  // int32 particle indices cap a scene at 2^31; past 80 % of the memory the run would swap or be killed.
  const double memory = machine_memory();
  if (total > 2.0e9 || (memory > 0.0 && total * bytes_per_particle_estimate > 0.8 * memory))
    throw SceneError(at + what + ", more than this machine's " + bytes_text(memory) +
                     " of memory can hold; raise particle_spacing or shrink the shape");
}

void check_grid_extent(const SceneSpec& scene) {
  // A grid exists when a behavior has a pair pass or a setup hook (which sees every particle's list).
  bool grid = false;
  for (const auto& b : scene.behaviors) {
    const usph_behavior_desc& d = b.loaded->desc;
    grid |= (d.hook_stages & (1u << USPH_STAGE_SETUP)) != 0;
    for (uint32_t p = 0; p < d.pass_count; ++p) grid |= d.passes[p].kind == USPH_PASS_PAIR;
  }
  if (!grid || scene.sets.empty()) return;
  const double support = scene.support_factor * scene.spacing;
  const double limit = double(core::NeighborGrid::max_cells(scene.dimensions) - 2);
  for (int a = 0; a < scene.dimensions; ++a) {
    if (scene.period_length[size_t(a)] > 0.0) continue;
    double lo = 0, hi = 0;
    size_t low_set = 0, high_set = 0;
    bool first = true;
    for (size_t k = 0; k < scene.sets.size(); ++k) {
      const ShapeSpec& sh = scene.sets[k].shape;
      if (!scene.sets[k].has_shape) continue;
      const double pad = sh.kind == ShapeSpec::Kind::box && sh.hollow ? sh.layers * scene.spacing : 0.0;
      const double l = sh.kind == ShapeSpec::Kind::sphere ? sh.center[size_t(a)] - sh.radius : sh.min[size_t(a)] - pad;
      const double h = sh.kind == ShapeSpec::Kind::sphere ? sh.center[size_t(a)] + sh.radius : sh.max[size_t(a)] + pad;
      if (first || l < lo) lo = l, low_set = k;
      if (first || h > hi) hi = h, high_set = k;
      first = false;
    }
    if ((hi - lo) / support + 2.0 <= limit) continue;
    const SetSpec& far = scene.sets[high_set];
    throw SceneError(scene.file.string() + ":" + std::to_string(far.shape.pos.line) + ":" +
                     std::to_string(far.shape.pos.column) + ": error: the sets span " + number_text(hi - lo) +
                     " m along " + std::string(1, char('x' + a)) + " (set '" + scene.sets[low_set].name + "' from " +
                     number_text(lo) + " m to set '" + far.name + "' at " + number_text(hi) +
                     " m), more than the neighbor grid addresses: " + number_text(limit, "%.0f") +
                     " cells of the support radius " + number_text(support, "%g") + " m, " +
                     number_text(limit * support) + " m; bring the sets closer or raise particle_spacing");
  }
}

}  // namespace usph::host
