// The surface of a cloud of particles, as a narrow-band level set and a triangle mesh (OpenVDB).
//
// Method: every particle rasterises a sphere of radius r = radius * d into a narrow-band level set
// (openvdb::tools::ParticlesToLevelSet, a union of spheres); the union is re-distanced from its zero crossing
// (fast sweeping, openvdb::tools::sdfToSdf: inside a union the values are distances to the nearest sphere, not
// to the surface), optionally smoothed by `smoothing` Gaussian iterations (openvdb::tools::LevelSetFilter), offset
// inward by e (a morphological closing: gaps up to about 2r between particles fill) and meshed at its zero
// crossing (openvdb::tools::volumeToMesh, quads split into triangles). The offset e is the one that gives a
// lattice cube of 12^3 particles its particles' own volume (12 d)^3 (found once per option set by secant steps;
// about 0.58 d for the defaults, smoothing having widened the surface): it then encloses the particles' volume.
// A ball of 20 spacings' radius comes back with its volume and area within a few per cent
// (tests/unit/test_particle_surface.cpp).
//
// This header keeps OpenVDB out of its includers; particle_surface.cpp is the only file that compiles it.
// Thread-safety: a ParticleSurface is used by one thread; OpenVDB runs its own TBB tasks inside.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <vector>

#include "triangle_mesh.hpp"

namespace usph::mesh {

struct SurfaceOptions {
  double spacing = 0.0;  // d, m (> 0)
  double radius = 1.0;   // sphere radius per particle, in d; [0.5, 4]
  double voxel = 0.5;    // voxel edge, in d; (0, radius / 1.5]: OpenVDB skips spheres under 1.5 voxels
  int smoothing = 1;     // Gaussian filter iterations (one-voxel width) on the level set; [0, 10]
};

// The inward offset e of the closing, in particle spacings, for these options (cached; thread-safe).
double closing_offset_in_spacings(const SurfaceOptions& o);

// What is wrong with `o` ("" when valid), in the words a scene error quotes.
std::string check_options(const SurfaceOptions& o);

class ParticleSurface {
 public:
  // Throws std::invalid_argument when check_options(o) is not empty. An empty `centres` gives an empty surface.
  ParticleSurface(const std::vector<std::array<double, 3>>& centres, const SurfaceOptions& o);
  ~ParticleSurface();
  ParticleSurface(const ParticleSurface&) = delete;
  ParticleSurface& operator=(const ParticleSurface&) = delete;

  const TriangleMesh& mesh() const { return mesh_; }
  // The level set as a .vdb file (one FloatGrid named "surface", class level set), written to a temporary name in
  // the same folder and renamed into place. Throws std::runtime_error on failure.
  void write_vdb(const std::filesystem::path& file) const;

 private:
  struct Grid;
  std::unique_ptr<Grid> grid_;
  TriangleMesh mesh_;
};

}  // namespace usph::mesh
