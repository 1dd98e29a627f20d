#include "mesh_output.hpp"

#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstring>

#include "output.hpp"

#ifdef USPH_HAVE_MESH
#include "mesh_library.hpp"
#endif

namespace usph::host {

bool mesh_output_available() {
#ifdef USPH_HAVE_MESH
  return true;
#else
  return false;
#endif
}

MeshWriter::MeshWriter(const SceneSpec& scene, std::filesystem::path dir)
    : spec_(scene.mesh), spacing_(scene.spacing), dir_(std::move(dir)) {
  // `mesh:` without sets or behaviors: every set that is not a boundary.
  if (spec_.enabled && spec_.selections.empty())
    for (const auto& s : scene.sets)
      if (!s.boundary) spec_.selections.push_back({s.name, false, {}});
#ifdef USPH_HAVE_MESH
  // The module loads now, so a missing one stops the run before its first step, not at its first frame.
  if (spec_.enabled) mesh_surface_function();
#endif
}

#ifdef USPH_HAVE_MESH

namespace {

std::vector<std::array<double, 3>> selected_centres(const core::Simulation& sim, const MeshOutputSpec::Selection& sel) {
  const core::ParticleStore& ps = sim.particles();
  const int32_t n = ps.size();
  std::vector<std::array<double, 3>> out;
  int set = -1, behavior = -1;
  if (sel.behavior) {
    for (int b = 0; b < sim.behavior_count(); ++b)
      if (sel.name == sim.behavior_id(b)) behavior = b;
  } else {
    for (size_t s = 0; s < sim.sets().size(); ++s)
      if (sim.sets()[s].name == sel.name) set = int(s);
  }
  for (int32_t i = 0; i < n; ++i) {
    const bool in = sel.behavior ? (behavior >= 0 && sim.weight_of(behavior, i) >= 0.5) : ps.sets()[i] == set;
    if (in) out.push_back({ps.x(0)[i], ps.x(1)[i], ps.x(2)[i]});
  }
  return out;
}

// A set or behavior name as part of a file name.
std::string file_safe(const std::string& name) {
  std::string out = name;
  for (char& c : out)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) c = '_';
  return out;
}

}  // namespace

void MeshWriter::write(const core::Simulation& sim, int index) {
  if (!spec_.enabled) return;
  const auto t0 = std::chrono::steady_clock::now();
  mesh::SurfaceOptions o;
  o.spacing = spacing_;
  o.radius = spec_.radius;
  o.voxel = spec_.voxel;
  o.smoothing = spec_.smoothing;
  for (const auto& sel : spec_.selections) {
    const auto centres = selected_centres(sim, sel);
    particles_ += int64_t(centres.size());
    char stem[160];
    std::snprintf(stem, sizeof stem, "mesh_%s_%05d", file_safe(sel.name).c_str(), index);
    mesh::TriangleMesh triangles;
    const std::filesystem::path vdb = dir_ / (std::string(stem) + ".vdb");
    mesh::SurfaceRequest request;
    request.centres = &centres;
    request.options = o;
    request.mesh = spec_.obj ? &triangles : nullptr;
    request.vdb = spec_.vdb ? &vdb : nullptr;
    mesh_surface_function()(request);
    if (spec_.obj) {
      char comment[256];
      std::snprintf(comment, sizeof comment, "usph surface of %s '%s' at t = %.9g s: %zu particles, radius %g d, voxel %g d, smoothing %d",
                    sel.behavior ? "behavior" : "set", sel.name.c_str(), sim.time(), centres.size(), spec_.radius,
                    spec_.voxel, spec_.smoothing);
      write_file_atomically(dir_ / (std::string(stem) + ".obj"), triangles.to_obj(comment));
    }
  }
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

#else

void MeshWriter::write(const core::Simulation&, int) {}

#endif

}  // namespace usph::host
