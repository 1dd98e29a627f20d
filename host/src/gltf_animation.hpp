// A skinned, animated glTF 2.0 mesh (loaded with assimp, skinned here by linear blend skinning) and points bound to
// its skin, for control particles that follow an animated character (Thuerey et al. 2006's animated targets; the
// paper's Fig. 4). Only gltf_animation.cpp includes assimp.
//
// Skinning (glTF 2.0 spec, "Skins"): a vertex at bind-space position x with joint weights w_b is at
//   x(t) = sum_b w_b G_b(t) B_b x,
// G_b(t) the joint node's global transform (every ancestor's local transform, animated ones from the animation's
// keys at t: translation and scale linear, rotation slerp) and B_b its inverse bind matrix. The cycle loops:
// t is taken modulo the animation's duration.
//
// Thread-safety: a loaded SkinnedMesh is immutable; pose() and move() may run concurrently.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace usph::host {

using Point3 = std::array<double, 3>;

// Why a glTF file cannot serve: names the file; the scene parser prefixes the key's file:line:column.
struct GltfError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Points bound to a skin: per point, up to four joints with weights (summing to 1) and the point's bind-space
// position (model units).
struct SkinBinding {
  std::vector<std::array<int, 4>> joints;
  std::vector<std::array<double, 4>> weights;
  std::vector<Point3> bind;
};

class SkinnedMesh {
 public:
  // Loads `file` and selects the animation called `animation`. Throws GltfError: the file is missing, is not a glTF
  // (assimp's reason quoted), has no skinned mesh, or has no animation of that name (the names it has are listed).
  SkinnedMesh(const std::filesystem::path& file, const std::string& animation);
  ~SkinnedMesh();
  SkinnedMesh(const SkinnedMesh&) = delete;
  SkinnedMesh& operator=(const SkinnedMesh&) = delete;

  double duration() const { return duration_; }  // s, one cycle
  const std::string& animation() const { return animation_; }
  size_t triangle_count() const { return triangles_.size(); }

  // The mesh's triangles (3 corners each, model units) posed at time t (s).
  std::vector<std::array<Point3, 3>> pose(double t) const;
  // The mesh's triangles in its bind pose (the skin's own space, where its weights were painted: limbs apart).
  std::vector<std::array<Point3, 3>> rest_pose() const;
  // Binds points given in the bind pose: each takes the skin weights at its nearest surface point that it lies
  // behind (the barycentric blend of that triangle's corners; the 4 largest kept, renormalised).
  SkinBinding bind_rest(const std::vector<Point3>& points) const;
  // Where bound points are at time t (model units).
  void move(const SkinBinding& binding, double t, std::vector<Point3>& out) const;

 private:
  struct Data;
  std::unique_ptr<Data> data_;
  std::vector<std::array<int, 3>> triangles_;  // vertex indices
  double duration_ = 0.0;
  std::string animation_;
  // Per joint, G_b(t) B_b (row-major 3x4).
  std::vector<std::array<double, 12>> joint_matrices(double t) const;
};

// The generalized winding number of a closed (or nearly closed) triangle mesh about p: 1 inside, 0 outside
// (Jacobson et al. 2013; robust to the cracks of meshes exported with split vertices).
double winding_number(const std::vector<std::array<Point3, 3>>& triangles, const Point3& p);
// The distance from p to the nearest point of the triangles.
double distance_to_triangles(const std::vector<std::array<Point3, 3>>& triangles, const Point3& p);
// The triangle nearest to p, and the barycentric coordinates of its point nearest to p; with facing_inwards, only
// among the triangles that p lies behind (inside of their outward normal), all of them where there is none.
size_t closest_triangle(const std::vector<std::array<Point3, 3>>& triangles, const Point3& p, std::array<double, 3>& bary,
                        bool facing_inwards = false);

}  // namespace usph::host
