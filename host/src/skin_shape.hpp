// glTF shapes and skinned kinematic sets (skin_shape.cpp), and where a posed character is (for skin_follow.csv).
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "gltf_animation.hpp"
#include "scene.hpp"

namespace usph::host {

struct Parser;

// `shape: {gltf: {...}}` into sh: loads the mesh (a GltfError becomes a scene error at its key), 3D only.
void parse_gltf_shape(const Parser& p, const YAML::Node& gltf_node, int dims, ShapeSpec& sh);
// Lattice points at the spacing inside the posed mesh.
std::vector<std::array<double, 3>> sample_gltf(const ShapeSpec& shape, double spacing);

// A glTF set's motion in scene coordinates: the skin at animation time `time0 + t`, scaled and placed, then the
// kinematic's rigid motion (rotation about center, offset) at t.
struct SkinnedMotion {
  SkinnedMotion(const ShapeSpec& shape, const KinematicSpec& kinematic, int dims);
  std::shared_ptr<const SkinnedMesh> mesh;
  double scale;
  Point3 origin;
  double time0;
  KinematicSpec rigid;
  int dims;
  void rigid_at(double t, double* R, double* T) const;
  Point3 to_scene(const Point3& model, const double* R, const double* T) const;
  // The skin's triangles at scene time t.
  std::vector<std::array<Point3, 3>> triangles(double t) const;
};

// `kinematic: {skin: true, ...}` on a glTF set whose particles were added at `points`.
void add_skinned_kinematic(core::Simulation& sim, int set, const ShapeSpec& shape, const KinematicSpec& kinematic,
                           int dims, const std::vector<std::array<double, 3>>& points);

}  // namespace usph::host
