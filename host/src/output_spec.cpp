// The scene's `output` (frames, format, surface meshes, checkpoints) and `render` (camera) settings.
#include <algorithm>
#include <cmath>

#include "scene.hpp"
#include "scene_parser.hpp"

namespace usph::host {

namespace {

std::vector<std::string> string_list(const Parser& p, const YAML::Node& n, const std::string& key,
                                     std::vector<SourcePos>* where = nullptr) {
  std::vector<std::string> out;
  if (n.IsScalar()) {
    out.push_back(n.Scalar());
    if (where) where->push_back(Parser::pos(n));
    return out;
  }
  if (!n.IsSequence() || n.size() == 0) p.fail(n, "expected a name or a sequence of names for '" + key + "', got " + Parser::describe(n));
  for (const auto& e : n) {
    out.push_back(p.string(e, key));
    if (where) where->push_back(Parser::pos(e));
  }
  return out;
}

void parse_mesh(const Parser& p, const YAML::Node& m, SceneSpec& scene) {
  MeshOutputSpec& spec = scene.mesh;
  spec.pos = Parser::pos(m);
#ifndef USPH_HAVE_MESH
  p.fail(m, "this usph was built without surface meshes: install OpenVDB (apt-get install libopenvdb-dev) and "
            "rebuild (scripts/build), or remove 'mesh' from 'output'");
#endif
  if (scene.dimensions != 3)
    p.fail(m, "surface meshes are 3D only: a 2D scene's particles are drawn by `usph render` (remove 'mesh' or set "
              "dimensions: 3)");
  spec.enabled = true;
  if (m.IsNull()) return;  // `mesh:` alone: every set that is not a boundary, with the defaults
  p.expect_map(m, "'mesh'");
  p.check_keys(m, {"sets", "behaviors", "format", "radius", "voxel", "smoothing"}, "'mesh'");
  for (const char* key : {"sets", "behaviors"})
    if (const YAML::Node n = m[key]) {
      std::vector<SourcePos> where;
      const auto names = string_list(p, n, key, &where);
      for (size_t k = 0; k < names.size(); ++k)
        spec.selections.push_back({names[k], std::string(key) == "behaviors", where[k]});
    }
  if (const YAML::Node f = m["format"]) {
    spec.obj = spec.vdb = false;
    std::vector<YAML::Node> items;
    if (f.IsSequence())
      for (const auto& e : f) items.push_back(e);
    else
      items.push_back(f);
    for (const auto& e : items) {
      const std::string name = p.string(e, "format");
      if (name == "obj") spec.obj = true;
      else if (name == "vdb") spec.vdb = true;
      else {
        std::string msg = "unknown mesh format '" + name + "'";
        if (auto near = closest_name(name, {"obj", "vdb"}); !near.empty()) msg += "; did you mean '" + near + "'?";
        p.fail(e, msg + " (expected obj, vdb or [obj, vdb])");
      }
    }
    if (f.IsSequence() && f.size() == 0) p.fail(f, "expected obj, vdb or [obj, vdb] for 'format', got an empty sequence");
  }
  if (m["radius"]) spec.radius = p.number_in(m["radius"], "radius", 0.5, 4.0, false, "a sphere radius in [0.5, 4] particle spacings");
  if (m["voxel"])
    spec.voxel = p.number_in(m["voxel"], "voxel", 0.1, spec.radius / 1.5, false,
                             "a voxel edge in [0.1, radius / 1.5] particle spacings (OpenVDB skips spheres under 1.5 "
                             "voxels; a finer voxel multiplies the mesh's memory and time by 1/voxel^2)");
  if (const YAML::Node sm = m["smoothing"]) {
    const double v = p.number_in(sm, "smoothing", 0.0, 10.0, false, "0 to 10 smoothing iterations");
    if (v != std::floor(v)) p.fail(sm, "expected an integer for 'smoothing', got '" + sm.Scalar() + "'");
    spec.smoothing = int(v);
  }
}

void parse_checkpoint(const Parser& p, const YAML::Node& c, SceneSpec& scene) {
  CheckpointSpec& spec = scene.checkpoint;
  spec.pos = Parser::pos(c);
  p.expect_map(c, "'checkpoint'");
  p.check_keys(c, {"every_frames", "every_seconds", "keep"}, "'checkpoint'");
  auto integer = [&](const YAML::Node& n, const char* key, double hi, const char* what) {
    const double v = p.number_in(n, key, 1.0, hi, false, what);
    if (v != std::floor(v)) p.fail(n, std::string("expected an integer for '") + key + "', got '" + n.Scalar() + "'");
    return int(v);
  };
  const YAML::Node frames = c["every_frames"], seconds = c["every_seconds"];
  if (frames && seconds)
    p.fail(seconds, "give 'every_frames' or 'every_seconds', not both (a checkpoint after every N frames, or once S "
                    "seconds of wall clock have passed)");
  if (!frames && !seconds)
    p.fail(c, "expected 'every_frames: N' (after every N-th frame) or 'every_seconds: S' (wall clock) in 'checkpoint'");
  if (frames) spec.every_frames = integer(frames, "every_frames", 1e6, "a frame count from 1 to 10^6");
  if (seconds) spec.every_seconds = p.number_in(seconds, "every_seconds", 0.0, 1e7, true, "wall-clock seconds > 0");
  if (c["keep"]) spec.keep = integer(c["keep"], "keep", 1000.0, "how many checkpoints to keep, 1 to 1000");
  spec.enabled = true;
}

}  // namespace

void parse_output(const Parser& p, const YAML::Node& out, SceneSpec& scene) {
  p.expect_map(out, "'output'");
  p.check_keys(out, {"dir", "format", "mesh", "checkpoint"}, "'output'");
  if (out["dir"]) scene.output_dir = p.string(out["dir"], "dir");
  if (out["format"]) {
    scene.output_format = p.string(out["format"], "format");
    if (scene.output_format != "vtk" && scene.output_format != "none")
      p.fail(out["format"], "unknown output format '" + scene.output_format + "' (expected vtk or none)");
  }
  if (const YAML::Node m = out["mesh"]) parse_mesh(p, m, scene);
  if (const YAML::Node c = out["checkpoint"]) parse_checkpoint(p, c, scene);
}

void parse_render(const Parser& p, const YAML::Node& r, SceneSpec& scene) {
  p.expect_map(r, "'render'");
  p.check_keys(r, {"camera"}, "'render'");
  const YAML::Node c = p.required(r, "camera", "'render'");
  p.expect_map(c, "'camera'");
  p.check_keys(c, {"projection", "position", "target", "up", "fov", "height"}, "'camera'");
  CameraSpec& cam = scene.camera;
  cam.given = true;
  const int dims = scene.dimensions;
  if (const YAML::Node pr = c["projection"]) {
    cam.projection = p.string(pr, "projection");
    if (cam.projection != "perspective" && cam.projection != "orthographic")
      p.fail(pr, "unknown projection '" + cam.projection + "' (expected perspective or orthographic)");
  }
  if (dims == 2) cam.projection = "orthographic";
  cam.target = p.vec(p.required(c, "target", "'camera'"), "target", dims);
  if (dims == 3) cam.position = p.vec(p.required(c, "position", "'camera'"), "position", 3);
  if (c["up"]) cam.up = p.vec(c["up"], "up", 3);
  if (c["fov"]) cam.fov = p.number_in(c["fov"], "fov", 1.0, 170.0, false, "a vertical field of view in [1, 170] degrees");
  if (cam.projection == "orthographic")
    cam.height = p.number_in(p.required(c, "height", "'camera' (orthographic)"), "height", 0.0, 1e9, true,
                             "the view's height in metres > 0");
  if (dims == 3) {
    const double dx = cam.position[0] - cam.target[0], dy = cam.position[1] - cam.target[1],
                 dz = cam.position[2] - cam.target[2];
    if (dx * dx + dy * dy + dz * dz == 0.0) p.fail(c["position"], "the camera's position equals its target");
  }
}

void check_mesh_selections(const SceneSpec& scene) {
  auto at = [&](const SourcePos& sp) {
    return scene.file.string() + ":" + std::to_string(sp.line) + ":" + std::to_string(sp.column) + ": error: ";
  };
  std::vector<std::string> sets, behaviors;
  for (const auto& s : scene.sets) sets.push_back(s.name);
  // Weights are blended per plugin behavior (instances merged), so a mesh selects by the plugin's behavior id.
  for (const auto& b : scene.behaviors)
    if (std::find(behaviors.begin(), behaviors.end(), b.plugin) == behaviors.end()) behaviors.push_back(b.plugin);
  for (const auto& sel : scene.mesh.selections) {
    const auto& names = sel.behavior ? behaviors : sets;
    if (std::find(names.begin(), names.end(), sel.name) != names.end()) continue;
    std::string msg = at(sel.pos) + "'mesh' names " + (sel.behavior ? "behavior" : "set") + " '" + sel.name +
                      "', which the scene does not " + (sel.behavior ? "use (a plugin behavior id)" : "define");
    if (auto near = closest_name(sel.name, names); !near.empty()) msg += "; did you mean '" + near + "'?";
    throw SceneError(msg + " (defined: " + Parser::joined(names) + ")");
  }
}

}  // namespace usph::host
