// The glTF shape, `shape: {gltf: {file, animation, scale, origin, time}}`: lattice points at the spacing inside a
// skinned mesh posed at `time` of its animation (winding number > 1/2), in scene coordinates x = origin + scale X
// (X in model units; the model's axes are the scene's: glTF is y up). With `kinematic: {skin: true}` the points are
// instead a lattice inside the mesh's bind pose, bound there to the skin and posed at `time`; they move with the
// skin, the kinematic's rigid motion applied on top.
#include "skin_shape.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "scene_parser.hpp"

namespace usph::host {

void parse_gltf_shape(const Parser& p, const YAML::Node& n, int dims, ShapeSpec& sh) {
  p.expect_map(n, "'gltf'");
  p.check_keys(n, {"file", "animation", "scale", "origin", "time"}, "'gltf'");
  if (dims != 3) p.fail(n, "a glTF shape needs a 3D scene (dimensions: 3)");
  sh.kind = ShapeSpec::Kind::gltf;
  const YAML::Node f = p.required(n, "file", "'gltf'");
  const YAML::Node a = p.required(n, "animation", "'gltf'");
  if (!f.IsScalar()) p.fail(f, "expected a path to a .gltf or .glb file for 'file', got " + Parser::describe(f));
  if (!a.IsScalar()) p.fail(a, "expected the name of one of the file's animations for 'animation', got " + Parser::describe(a));
  std::filesystem::path file = f.Scalar();
  if (file.is_relative()) file = std::filesystem::path(p.file).parent_path() / file;
  try {
    sh.skin = std::make_shared<const SkinnedMesh>(file, a.Scalar());
  } catch (const GltfError& e) {
    const std::string why = e.what();
    p.fail(why.find("has no animation") != std::string::npos ? a : f, why);
  }
  if (n["scale"]) sh.skin_scale = p.number_in(n["scale"], "scale", 0.0, 1e6, true, "metres per model unit > 0");
  if (n["origin"]) sh.origin = p.vec(n["origin"], "origin", dims);
  if (n["time"]) sh.skin_time = p.number_in(n["time"], "time", 0.0, 1e6, false, "a time of the animation in s (>= 0)");
  // The posed mesh's bounding box bounds the particle count and the grid.
  sh.min = {INFINITY, INFINITY, INFINITY}, sh.max = {-INFINITY, -INFINITY, -INFINITY};
  for (const auto& tri : sh.skin->pose(sh.skin_time))
    for (const Point3& c : tri)
      for (size_t k = 0; k < 3; ++k) {
        sh.min[k] = std::min(sh.min[k], sh.origin[k] + sh.skin_scale * c[k]);
        sh.max[k] = std::max(sh.max[k], sh.origin[k] + sh.skin_scale * c[k]);
      }
}

namespace {

// Lattice points lo + (i + 1/2) s inside [lo, hi] that the winding number of tris puts inside (tested in parallel,
// kept in lattice order).
std::vector<Point3> lattice_inside(const std::vector<std::array<Point3, 3>>& tris, const Point3& lo, const Point3& hi, double s) {
  int64_t n[3];
  for (size_t a = 0; a < 3; ++a) n[a] = std::max<int64_t>(0, int64_t(std::floor((hi[a] - lo[a]) / s + 1e-9)));
  const int64_t total = n[0] * n[1] * n[2];
  auto point = [&](int64_t q) {
    const int64_t i = q % n[0], j = (q / n[0]) % n[1], k = q / (n[0] * n[1]);
    return Point3{lo[0] + (double(i) + 0.5) * s, lo[1] + (double(j) + 0.5) * s, lo[2] + (double(k) + 0.5) * s};
  };
  std::vector<uint8_t> inside(size_t(total), 0);
  tbb::parallel_for(int64_t(0), total, [&](int64_t q) { inside[size_t(q)] = winding_number(tris, point(q)) > 0.5 ? 1 : 0; });
  std::vector<Point3> out;
  for (int64_t q = 0; q < total; ++q)
    if (inside[size_t(q)]) out.push_back(point(q));
  return out;
}

// A skinned set's points: a lattice (spacing d) inside the bind pose, bound there (where the limbs are apart, so a
// point in the chest takes the chest's weights), then moved to the shape's pose time; `at` gets them in scene
// coordinates.
SkinBinding rest_binding(const ShapeSpec& sh, double d, std::vector<Point3>& at) {
  const auto rest = sh.skin->rest_pose();
  Point3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (const auto& tri : rest)
    for (const Point3& c : tri)
      for (size_t k = 0; k < 3; ++k) lo[k] = std::min(lo[k], c[k]), hi[k] = std::max(hi[k], c[k]);
  SkinBinding b = sh.skin->bind_rest(lattice_inside(rest, lo, hi, d / sh.skin_scale));
  sh.skin->move(b, sh.skin_time, at);
  for (Point3& x : at)
    for (size_t k = 0; k < 3; ++k) x[k] = sh.origin[k] + sh.skin_scale * x[k];
  return b;
}

}  // namespace

std::vector<std::array<double, 3>> sample_gltf(const ShapeSpec& sh, double d) {
  std::vector<Point3> out;
  if (sh.skin_rest) {
    rest_binding(sh, d, out);
    return out;
  }
  // A free set (the fluid): a lattice of the scene inside the posed mesh.
  auto tris = sh.skin->pose(sh.skin_time);
  for (auto& tri : tris)
    for (Point3& c : tri)
      for (size_t k = 0; k < 3; ++k) c[k] = sh.origin[k] + sh.skin_scale * c[k];
  return lattice_inside(tris, sh.min, sh.max, d);
}

SkinnedMotion::SkinnedMotion(const ShapeSpec& sh, const KinematicSpec& k, int dims)
    : mesh(sh.skin), scale(sh.skin_scale), origin(sh.origin), time0(sh.skin_time), rigid(k), dims(dims) {}

Point3 SkinnedMotion::to_scene(const Point3& model, const double* R, const double* T) const {
  Point3 x, out;
  for (size_t a = 0; a < 3; ++a) x[a] = origin[a] + scale * model[a] - rigid.center[a];
  for (size_t a = 0; a < 3; ++a) out[a] = rigid.center[a] + T[a] + R[3 * a] * x[0] + R[3 * a + 1] * x[1] + R[3 * a + 2] * x[2];
  return out;
}

void SkinnedMotion::rigid_at(double t, double* R, double* T) const { rigid_motion_at(rigid, dims, t, R, T); }

std::vector<std::array<Point3, 3>> SkinnedMotion::triangles(double t) const {
  double R[9], T[3];
  rigid_at(t, R, T);
  auto tris = mesh->pose(time0 + t);
  for (auto& tri : tris)
    for (Point3& c : tri) c = to_scene(c, R, T);
  return tris;
}

void add_skinned_kinematic(core::Simulation& sim, int set, const ShapeSpec& sh, const KinematicSpec& k, int dims,
                           const std::vector<std::array<double, 3>>& points) {
  auto motion = std::make_shared<SkinnedMotion>(sh, k, dims);
  // The binding of the points sample_gltf gave (recomputed: the same lattice, in the same order), matched by
  // position, as earlier sets may have thinned them.
  std::vector<Point3> at;
  const SkinBinding all = rest_binding(sh, sim.settings().spacing, at);
  std::map<Point3, size_t> index;
  for (size_t i = 0; i < at.size(); ++i) index.emplace(at[i], i);
  auto binding = std::make_shared<SkinBinding>();
  for (const auto& p : points) {
    const auto it = index.find(p);
    if (it == index.end()) throw std::logic_error("add_skinned_kinematic: a point that the glTF shape did not give");
    binding->joints.push_back(all.joints[it->second]);
    binding->weights.push_back(all.weights[it->second]);
    binding->bind.push_back(all.bind[it->second]);
  }
  sim.set_kinematic_points(set, [motion, binding](double t, std::vector<std::array<double, 3>>& out) {
    double R[9], T[3];
    motion->rigid_at(t, R, T);
    motion->mesh->move(*binding, motion->time0 + t, out);
    for (Point3& x : out) x = motion->to_scene(x, R, T);
  });
}

}  // namespace usph::host
