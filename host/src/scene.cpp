#include "scene.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "scene_parser.hpp"
#include "set_overlap.hpp"
#include "skin_shape.hpp"

namespace fs = std::filesystem;

namespace usph::host {

namespace {

void parse_settings(const Parser& p, const YAML::Node& s, SceneSpec& scene) {
  p.expect_map(s, "'scene'");
  p.check_keys(s, {"dimensions", "end", "fps", "particle_spacing", "support_factor", "kernel", "max_dt", "min_dt", "cfl",
                   "max_speed", "max_rejected_share", "max_particles", "periodic", "output", "render", "plugin_paths"},
               "'scene'");
  const YAML::Node dims = p.required(s, "dimensions", "'scene'");
  const double d = p.number(dims, "dimensions");
  if (d != 2.0 && d != 3.0) p.fail(dims, "'dimensions' = " + dims.Scalar() + " is out of range: expected 2 or 3");
  scene.dimensions = int(d);
  scene.end = p.number_in(p.required(s, "end", "'scene'"), "end", 0.0, 1e9, true, "a time in seconds > 0");
  if (s["fps"]) scene.fps = p.number_in(s["fps"], "fps", 0.0, 1e6, true, "frames per second > 0");
  scene.spacing = p.number_in(p.required(s, "particle_spacing", "'scene'"), "particle_spacing", 0.0, 1e6, true,
                              "a length in metres > 0");
  if (s["support_factor"])
    scene.support_factor = p.number_in(s["support_factor"], "support_factor", 1.2, 4.0, false,
                                       "a factor in [1.2, 4] (support radius H = factor x particle_spacing)");
  if (const YAML::Node k = s["kernel"]) {
    const std::string name = p.string(k, "kernel");
    if (name == "cubic_spline")
      scene.kernel = USPH_KERNEL_CUBIC_SPLINE;
    else if (name == "wendland_c2")
      scene.kernel = USPH_KERNEL_WENDLAND_C2;
    else {
      std::string msg = "unknown kernel '" + name + "'";
      if (auto near = closest_name(name, {"cubic_spline", "wendland_c2"}); !near.empty()) msg += "; did you mean '" + near + "'?";
      p.fail(k, msg + " (expected cubic_spline or wendland_c2)");
    }
  }
  scene.max_dt = s["max_dt"] ? p.number_in(s["max_dt"], "max_dt", 0.0, 1e3, true, "a time step in seconds > 0")
                             : 1.0 / scene.fps;
  if (s["min_dt"]) scene.min_dt = p.number_in(s["min_dt"], "min_dt", 0.0, 1e3, true, "a time step in seconds > 0");
  if (scene.min_dt > scene.max_dt)
    p.fail(s["min_dt"] ? s["min_dt"] : s, "'min_dt' (" + std::to_string(scene.min_dt) + " s) exceeds 'max_dt' (" +
                                               std::to_string(scene.max_dt) + " s)");
  if (s["cfl"]) scene.cfl = p.number_in(s["cfl"], "cfl", 0.0, 10.0, true, "a Courant factor in (0, 10]");
  if (s["max_particles"]) {
    scene.max_particles = p.number_in(s["max_particles"], "max_particles", 1.0, 1e15, false,
                                      "a particle count >= 1 (a scene needing more is refused before it is built)");
    scene.max_particles_pos = Parser::pos(s["max_particles"]);
  }
  if (s["fps"]) scene.fps_pos = Parser::pos(s["fps"]);
  if (scene.end * scene.fps > max_frames) {
    char msg[200];
    std::snprintf(msg, sizeof msg, "end %g s at %g frames per second would write %.4g frames, more than the %.0f a "
                  "run may write; lower fps or end", scene.end, scene.fps, scene.end * scene.fps, max_frames);
    p.fail(s["fps"] ? s["fps"] : s["end"], msg);
  }
  if (s["max_speed"])
    scene.max_speed = p.number_in(s["max_speed"], "max_speed", 0.0, 1e8, true, "a speed in m/s > 0 (a faster particle means the run blew up)");
  if (s["max_rejected_share"])
    scene.max_rejected_share = p.number_in(s["max_rejected_share"], "max_rejected_share", 0.0, 1.0, true,
                                           "a share in (0, 1] of the last 64 attempted steps (1: never stop for rejections)");
  if (const YAML::Node per = s["periodic"]) {
    p.expect_map(per, "'periodic'");
    p.check_keys(per, {"x", "y", "z"}, "'periodic'");
    for (auto it = per.begin(); it != per.end(); ++it) {
      const int axis = it->first.Scalar()[0] - 'x';
      if (axis >= scene.dimensions) p.fail(it->first, "axis '" + it->first.Scalar() + "' is not periodic-capable in a 2D scene");
      const auto range = p.vec(it->second, "periodic." + it->first.Scalar(), 2);
      if (!(range[1] > range[0])) p.fail(it->second, "periodic range must have max > min");
      scene.period_min[size_t(axis)] = range[0];
      scene.period_length[size_t(axis)] = range[1] - range[0];
    }
  }
  if (const YAML::Node out = s["output"]) parse_output(p, out, scene);
  if (const YAML::Node r = s["render"]) parse_render(p, r, scene);
  if (const YAML::Node pp = s["plugin_paths"]) {
    if (!pp.IsSequence()) p.fail(pp, "expected a sequence of folders for 'plugin_paths', got " + Parser::describe(pp));
    for (const auto& e : pp) {
      fs::path dir = p.string(e, "plugin_paths");
      if (dir.is_relative()) dir = scene.file.parent_path() / dir;
      scene.plugin_paths.push_back(dir);
    }
  }
}

}  // namespace

ShapeSpec parse_shape(const Parser& p, const YAML::Node& n, int dims) {
  p.expect_map(n, "'shape'");
  p.check_keys(n, {"box", "sphere", "sheet", "tube", "gltf", "hollow", "layers", "open_top", "cut"}, "'shape'");
  ShapeSpec sh;
  sh.pos = Parser::pos(n);
  const bool box = bool(n["box"]), sphere = bool(n["sphere"]), sheet = bool(n["sheet"]), tube = bool(n["tube"]);
  const bool gltf = bool(n["gltf"]);
  if (int(box) + int(sphere) + int(sheet) + int(tube) + int(gltf) != 1)
    p.fail(n, "a shape needs exactly one of 'box', 'sphere', 'sheet', 'tube' or 'gltf'");
  if (sheet || tube || gltf) {
    if (sheet) parse_sheet(p, n["sheet"], dims, sh);
    else if (tube) parse_tube(p, n["tube"], dims, sh);
    else parse_gltf_shape(p, n["gltf"], dims, sh);
    for (const char* key : {"hollow", "layers", "open_top", "cut"})
      if (n[key])
        p.fail(n[key], std::string("'") + key +
                           (key == std::string("cut") ? "' is for boxes and spheres; " : "' is for boxes; ") +
                           (gltf ? "a glTF shape is the inside of its mesh" : "a sheet or tube is one particle thick"));
    return sh;
  }
  if (box) {
    const YAML::Node b = n["box"];
    p.expect_map(b, "'box'");
    p.check_keys(b, {"min", "max"}, "'box'");
    sh.kind = ShapeSpec::Kind::box;
    sh.min = p.vec(p.required(b, "min", "'box'"), "min", dims);
    sh.max = p.vec(p.required(b, "max", "'box'"), "max", dims);
    for (int a = 0; a < dims; ++a)
      if (!(sh.max[size_t(a)] > sh.min[size_t(a)]))
        p.fail(b["max"], "box 'max' must exceed 'min' on every axis (axis " + std::string(1, char('x' + a)) + ")");
  } else {
    const YAML::Node s = n["sphere"];
    p.expect_map(s, "'sphere'");
    p.check_keys(s, {"center", "radius"}, "'sphere'");
    sh.kind = ShapeSpec::Kind::sphere;
    sh.center = p.vec(p.required(s, "center", "'sphere'"), "center", dims);
    sh.radius = p.number_in(p.required(s, "radius", "'sphere'"), "radius", 0.0, 1e6, true, "a radius in metres > 0");
  }
  if (n["hollow"]) sh.hollow = p.boolean(n["hollow"], "hollow");
  if (sh.hollow && sh.kind != ShapeSpec::Kind::box) p.fail(n["hollow"], "'hollow' is supported for boxes only");
  if (n["layers"]) sh.layers = int(p.number_in(n["layers"], "layers", 1, 8, false, "an integer from 1 to 8"));
  if (n["open_top"]) sh.open_top = p.boolean(n["open_top"], "open_top");
  if (const YAML::Node c = n["cut"]) {
    if (!c.IsSequence() || c.size() == 0)
      p.fail(c, "expected a sequence of boxes and spheres for 'cut' (each {box: {min, max}} or {sphere: {center, "
                "radius}}), got " + (c.IsSequence() ? std::string("an empty sequence") : Parser::describe(c)));
    for (const YAML::Node& e : c) {
      p.expect_map(e, "an entry of 'cut'");
      p.check_keys(e, {"box", "sphere"}, "an entry of 'cut'");
      sh.cuts.push_back(parse_shape(p, e, dims));
    }
  }
  return sh;
}

namespace {

void parse_sets(const Parser& p, const YAML::Node& sets, SceneSpec& scene) {
  p.expect_map(sets, "'sets'");
  for (auto it = sets.begin(); it != sets.end(); ++it) {
    SetSpec set;
    set.name = it->first.Scalar();
    set.pos = Parser::pos(it->first);
    const YAML::Node n = it->second;
    p.expect_map(n, "set '" + set.name + "'");
    p.check_keys(n, {"shape", "emit", "boundary", "behaviors", "velocity", "pinned", "kinematic", "density", "interacts_with",
                     "overlaps"},
                 "set '" + set.name + "'");
    if (n["emit"]) set.emit = parse_emit(p, n["emit"], scene.dimensions);
    if (n["shape"] || !set.emit) set.shape = parse_shape(p, p.required(n, "shape", "set '" + set.name + "' (or 'emit')"), scene.dimensions);
    else set.has_shape = false, set.shape.pos = set.emit->pos;
    if (!set.has_shape && n["pinned"]) p.fail(n["pinned"], "set '" + set.name + "' has no shape to pin: its particles come from its emitter");
    if (n["boundary"]) set.boundary = p.boolean(n["boundary"], "boundary");
    if (n["overlaps"]) set.overlaps = p.boolean(n["overlaps"], "overlaps");
    if (n["density"]) set.density = p.number_in(n["density"], "density", 0.0, 1e6, true, "a density in kg/m^3 > 0");
    parse_set_motion(p, n, set, scene.dimensions);
    if (const YAML::Node b = n["behaviors"]) {
      if (!b.IsSequence()) p.fail(b, "expected a sequence of behavior names for 'behaviors', got " + Parser::describe(b));
      for (const auto& e : b) {
        BehaviorUse u;
        u.pos = Parser::pos(e);
        if (e.IsScalar()) {
          u.name = e.Scalar();
        } else if (e.IsMap()) {
          p.check_keys(e, {"use", "weight", "driver", "interpolation"}, "a behavior entry");
          u.name = p.string(p.required(e, "use", "a behavior entry"), "use");
          if (const YAML::Node w = e["weight"]; w && w.IsSequence()) {
            u.track = p.track(w, e, "weight", [&](const YAML::Node& at, double v) {
              if (v < 0.0 || v > 1.0) p.fail(at, "'weight' = " + at.Scalar() + " is out of range: expected a weight in [0, 1]");
            });
          } else if (w) {
            u.weight = p.number_in(w, "weight", 0.0, 1.0, false, "a weight in [0, 1]");
          }
          if (!u.track && (e["driver"] || e["interpolation"]))
            p.fail(e["driver"] ? e["driver"] : e["interpolation"], "'driver' and 'interpolation' need a weight track [[k, w], ...]");
        } else {
          p.fail(e, "expected a behavior name or {use: NAME, weight: W}, got " + Parser::describe(e));
        }
        set.behaviors.push_back(u);
      }
    }
    if (const YAML::Node w = n["interacts_with"]) {
      if (!w.IsSequence()) p.fail(w, "expected a sequence of set names for 'interacts_with'");
      set.interacts_with.emplace();
      for (const auto& e : w) {
        set.interacts_with->push_back(p.string(e, "interacts_with"));
        set.interacts_with_pos.push_back(Parser::pos(e));
      }
    }
    if (set.boundary && !set.behaviors.empty())
      p.fail(n["behaviors"], "boundary set '" + set.name + "' is static and takes no behaviors (a wall that carries "
                             "a behavior, such as heat, is a set with pinned: true)");
    if (set.boundary && set.pinned) p.fail(n["pinned"], "boundary set '" + set.name + "' is static already; 'pinned' is for sets with behaviors");
    if (set.boundary && set.kinematic) p.fail(n["kinematic"], "boundary set '" + set.name + "' is static; a moving wall is a set with 'kinematic' and no 'boundary'");
    if (!set.has_shape && set.kinematic) p.fail(n["kinematic"], "set '" + set.name + "' has no shape to move: its particles come from its emitter");
    if (set.kinematic && set.kinematic->skin && set.shape.kind != ShapeSpec::Kind::gltf)
      p.fail(n["kinematic"]["skin"], "'skin: true' moves a set with the animation of its glTF shape; set '" + set.name +
                                         "' has no 'shape: {gltf: ...}'");
    if (set.kinematic && set.kinematic->skin) set.shape.skin_rest = true;
    scene.sets.push_back(std::move(set));
  }
  if (scene.sets.empty()) p.fail(sets, "the scene defines no particle sets");
  check_emitters(p, sets, scene);
}

}  // namespace

YAML::Node load_yaml_file(const fs::path& file, const std::string& what) {
  std::ifstream in(file);
  if (!in) throw SceneError(file.string() + ": error: cannot open the " + what + " file");
  try {
    return YAML::Load(in);
  } catch (const YAML::ParserException& e) {
    throw SceneError(file.string() + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": error: invalid YAML: " + e.msg);
  }
}

SceneSpec parse_scene(const fs::path& file) {
  SceneSpec scene;
  scene.file = file;
  Parser p{file.string()};
  const YAML::Node root = load_yaml_file(file, "scene");
  if (!root.IsMap()) throw SceneError(file.string() + ":1:1: error: expected a mapping with 'scene', 'behaviors' and 'sets'");
  p.check_keys(root, {"scene", "behaviors", "sets"}, "the top level");
  parse_settings(p, p.required(root, "scene", "the top level"), scene);
  scene.output_dir = scene.output_dir.empty() ? fs::path("out") / file.stem() : scene.output_dir;
  if (const YAML::Node bs = root["behaviors"]) {
    p.expect_map(bs, "'behaviors'");
    for (auto it = bs.begin(); it != bs.end(); ++it) {
      BehaviorSpec b;
      b.name = it->first.Scalar();
      b.pos = Parser::pos(it->first);
      b.node = it->second;
      p.expect_map(b.node, "behavior '" + b.name + "'");
      const YAML::Node plugin = p.required(b.node, "plugin", "behavior '" + b.name + "'");
      b.plugin = p.string(plugin, "plugin");
      b.plugin_pos = Parser::pos(plugin);
      scene.behaviors.push_back(std::move(b));
    }
  }
  parse_sets(p, p.required(root, "sets", "the top level"), scene);
  // Cross references: behaviors named by sets, sets named by interacts_with.
  std::vector<std::string> behavior_names, set_names;
  for (const auto& b : scene.behaviors) behavior_names.push_back(b.name);
  for (const auto& s : scene.sets) set_names.push_back(s.name);
  auto at = [&](const SourcePos& sp) {
    return file.string() + ":" + std::to_string(sp.line) + ":" + std::to_string(sp.column) + ": error: ";
  };
  for (const auto& s : scene.sets) {
    for (const auto& u : s.behaviors)
      if (std::find(behavior_names.begin(), behavior_names.end(), u.name) == behavior_names.end()) {
        std::string msg = at(u.pos) + "set '" + s.name + "' uses behavior '" + u.name + "', which 'behaviors' does not define";
        if (auto near = closest_name(u.name, behavior_names); !near.empty()) msg += "; did you mean '" + near + "'?";
        throw SceneError(msg + " (defined: " + Parser::joined(behavior_names) + ")");
      }
    if (s.interacts_with)
      for (size_t k = 0; k < s.interacts_with->size(); ++k)
        if (const std::string& o = (*s.interacts_with)[k]; std::find(set_names.begin(), set_names.end(), o) == set_names.end()) {
          std::string msg = at(s.interacts_with_pos[k]) + "set '" + s.name + "' interacts with unknown set '" + o + "'";
          if (auto near = closest_name(o, set_names); !near.empty()) msg += "; did you mean '" + near + "'?";
          throw SceneError(msg);
        }
  }
  check_mesh_selections(scene);
  return scene;
}

namespace {

std::array<double, 3> property_value(const Parser& p, const YAML::Node& n, const usph_property_desc& pd, int dims,
                                     const std::string& behavior) {
  const std::string key = pd.name;
  std::array<double, 3> v{};
  std::ostringstream range;
  // A dimensionless unit ("1") is not appended: "[0, 1] 1" reads as a typo.
  const bool has_unit = pd.unit && *pd.unit && std::string(pd.unit) != "1";
  range << "a value in [" << pd.min_value << ", " << pd.max_value << "]" << (has_unit ? std::string(" ") + pd.unit : "");
  auto check = [&](const YAML::Node& e, double x) {
    if (x < pd.min_value || x > pd.max_value)
      p.fail(e, "'" + key + "' = " + e.Scalar() + " of behavior '" + behavior + "' is out of range: expected " + range.str());
  };
  switch (pd.type) {
    case USPH_PROP_REAL:
      v[0] = p.number(n, key);
      check(n, v[0]);
      break;
    case USPH_PROP_INT:
      v[0] = p.number(n, key);
      if (v[0] != std::floor(v[0])) p.fail(n, "expected an integer for '" + key + "', got '" + n.Scalar() + "'");
      check(n, v[0]);
      break;
    case USPH_PROP_BOOL: v[0] = p.boolean(n, key) ? 1.0 : 0.0; break;
    case USPH_PROP_ENUM: {
      const std::string s = p.string(n, key);
      std::vector<std::string> options;
      std::stringstream ss(pd.enum_values);
      for (std::string o; std::getline(ss, o, '|');) options.push_back(o);
      auto it = std::find(options.begin(), options.end(), s);
      if (it == options.end()) {
        std::string msg = "unknown value '" + s + "' for '" + key + "'";
        if (auto near = closest_name(s, options); !near.empty()) msg += "; did you mean '" + near + "'?";
        p.fail(n, msg + " (expected one of: " + Parser::joined(options) + ")");
      }
      v[0] = double(it - options.begin());
      break;
    }
    case USPH_PROP_VEC3: {
      v = p.vec(n, key, dims);
      for (int a = 0; a < dims; ++a) check(n[a], v[size_t(a)]);
      break;
    }
  }
  return v;
}

}  // namespace

namespace {

std::string channel_shape(const usph_channel_desc& c) {
  const char* type = c.type == USPH_CHANNEL_REAL ? "real" : c.type == USPH_CHANNEL_INT32 ? "int32" : "particle_index";
  return std::string(type) + " x" + std::to_string(c.components) + ((c.flags & USPH_CHANNEL_RAGGED) ? " ragged" : "");
}

// Behaviors share a channel by name; two declarations of one name must agree on type and shape. Checked here, at
// the scene's lines, so that `usph check` finds what `usph run` would refuse.
void check_channel_clashes(const Parser& p, const SceneSpec& scene) {
  for (size_t b = 0; b < scene.behaviors.size(); ++b)
    for (size_t a = 0; a < b; ++a) {
      const LoadedBehavior* la = scene.behaviors[a].loaded;
      const LoadedBehavior* lb = scene.behaviors[b].loaded;
      if (la == lb) continue;
      for (const auto& cb : lb->channels)
        for (const auto& ca : la->channels) {
          if (std::string(ca.name) != cb.name) continue;
          const std::string sa = channel_shape(ca), sb = channel_shape(cb);
          if (sa == sb) continue;
          const BehaviorSpec& A = scene.behaviors[a];
          const BehaviorSpec& B = scene.behaviors[b];
          p.fail(B.node["plugin"], "behavior '" + B.name + "' (plugin " + B.plugin + ") declares channel '" + cb.name +
                                       "' as " + sb + ", but behavior '" + A.name + "' (plugin " + A.plugin + ", line " +
                                       std::to_string(A.plugin_pos.line) + ") declares it as " + sa +
                                       ": behaviors share a channel by name only with the same type and shape; "
                                       "rename the channel in one of the plugins");
        }
    }
}

// Instances of one plugin are blended into one call with weight-averaged properties; an enum cannot be averaged,
// so every instance of a plugin must give its enum properties the same value.
void check_enum_agreement(const Parser& p, const SceneSpec& scene) {
  for (size_t b = 0; b < scene.behaviors.size(); ++b)
    for (size_t a = 0; a < b; ++a) {
      const BehaviorSpec& A = scene.behaviors[a];
      const BehaviorSpec& B = scene.behaviors[b];
      if (A.loaded != B.loaded) continue;
      const usph_behavior_desc& d = B.loaded->desc;
      for (uint32_t k = 0; k < d.property_count; ++k) {
        const usph_property_desc& pd = d.properties[k];
        if (pd.type != USPH_PROP_ENUM || A.values[k][0] == B.values[k][0]) continue;
        std::vector<std::string> options;
        std::stringstream ss(pd.enum_values);
        for (std::string o; std::getline(ss, o, '|');) options.push_back(o);
        auto name = [&](double v) { return size_t(v) < options.size() ? options[size_t(v)] : std::to_string(v); };
        const YAML::Node at = B.node[pd.name] ? B.node[pd.name] : B.node["plugin"];
        p.fail(at, "behavior '" + B.name + "' has " + pd.name + " = " + name(B.values[k][0]) + ", but behavior '" +
                       A.name + "' (line " + std::to_string(A.plugin_pos.line) + ") of the same plugin has " +
                       name(A.values[k][0]) + ": instances of one plugin are blended into one call, and an enum "
                       "property cannot be averaged; give both the same " + pd.name);
      }
    }
}

}  // namespace

void resolve_scene(SceneSpec& scene, PluginLoader& loader) {
  Parser p{scene.file.string()};
  for (const auto& dir : scene.plugin_paths) loader.add_search_dir(dir);
  const std::vector<Candidate> candidates = loader.discover();
  for (auto& b : scene.behaviors) {
    LoadResult r = loader.load_behavior(b.plugin, candidates);
    if (!r.ok()) p.fail(b.node["plugin"], "behavior '" + b.name + "' (plugin '" + b.plugin + "'): " + r.message);
    b.loaded = loader.find(b.plugin);
    const usph_behavior_desc& d = b.loaded->desc;
    std::vector<std::string> allowed{"plugin"};
    for (uint32_t k = 0; k < d.property_count; ++k) allowed.push_back(d.properties[k].name);
    p.check_keys(b.node, allowed, "behavior '" + b.name + "' (plugin " + b.plugin + ")");
    b.values.assign(d.property_count, {0.0, 0.0, 0.0});
    for (uint32_t k = 0; k < d.property_count; ++k) {
      const usph_property_desc& pd = d.properties[k];
      if (const YAML::Node n = b.node[pd.name]; n && n.IsMap()) {
        p.check_keys(n, {"track", "driver", "interpolation"}, "the track of '" + std::string(pd.name) + "'");
        if (!(pd.flags & USPH_PROP_ANIMATABLE))
          p.fail(n, "property '" + std::string(pd.name) + "' of plugin " + b.plugin + " is not animatable");
        if (pd.type != USPH_PROP_REAL && pd.type != USPH_PROP_INT)
          p.fail(n, "only scalar properties take tracks; '" + std::string(pd.name) + "' is not scalar");
        const YAML::Node keys = p.required(n, "track", "the track of '" + std::string(pd.name) + "'");
        core::Track t = p.track(keys, n, pd.name, [&](const YAML::Node& at, double v) {
          if (v < pd.min_value || v > pd.max_value) {
            std::ostringstream range;
            range << "a value in [" << pd.min_value << ", " << pd.max_value << "]";
            p.fail(at, "'" + std::string(pd.name) + "' = " + at.Scalar() + " of behavior '" + b.name +
                           "' is out of range: expected " + range.str());
          }
        });
        if (!t.time_driven() && !(pd.flags & USPH_PROP_PER_PARTICLE))
          p.fail(n["driver"], "property '" + std::string(pd.name) + "' cannot vary per particle, so only time drives it");
        b.values[k] = {t.keys.front().second, 0.0, 0.0};
        b.tracks.resize(d.property_count);
        b.tracks[k] = std::move(t);
      } else if (n) {
        b.values[k] = property_value(p, n, pd, scene.dimensions, b.name);
      } else if (pd.flags & USPH_PROP_DERIVED) {
        b.values[k] = {std::nan(""), std::nan(""), std::nan("")};
      } else {
        b.values[k] = {pd.default_value[0], pd.default_value[1], scene.dimensions == 3 ? pd.default_value[2] : 0.0};
      }
    }
  }
  check_channel_clashes(p, scene);
  check_enum_agreement(p, scene);
}

namespace {
// Whether x lies in one of the shape's cuts (their boundary included).
bool in_cut(const ShapeSpec& sh, const std::array<double, 3>& x, int dims) {
  for (const ShapeSpec& c : sh.cuts) {
    bool inside = true;
    double r2 = 0.0;
    for (int a = 0; a < dims; ++a) {
      const size_t k = size_t(a);
      if (c.kind == ShapeSpec::Kind::box) inside = inside && x[k] >= c.min[k] && x[k] <= c.max[k];
      else r2 += (x[k] - c.center[k]) * (x[k] - c.center[k]);
    }
    if (c.kind == ShapeSpec::Kind::sphere) inside = r2 <= c.radius * c.radius;
    if (inside) return true;
  }
  return false;
}
}  // namespace

std::vector<std::array<double, 3>> sample_shape(const ShapeSpec& sh, int dims, double d) {
  if (sh.kind == ShapeSpec::Kind::sheet || sh.kind == ShapeSpec::Kind::tube) return sample_sheet(sh, dims, d);
  if (sh.kind == ShapeSpec::Kind::gltf) return sample_gltf(sh, d);
  std::vector<std::array<double, 3>> out;
  std::array<double, 3> lo{}, hi{};
  int64_t n[3] = {1, 1, 1};
  if (sh.kind == ShapeSpec::Kind::box) {
    const double pad = sh.hollow ? sh.layers * d : 0.0;
    for (int a = 0; a < dims; ++a) {
      lo[size_t(a)] = sh.min[size_t(a)] - pad;
      hi[size_t(a)] = sh.max[size_t(a)] + pad;
    }
  } else {
    for (int a = 0; a < dims; ++a) {
      lo[size_t(a)] = sh.center[size_t(a)] - sh.radius;
      hi[size_t(a)] = sh.center[size_t(a)] + sh.radius;
    }
  }
  // Lattice points at lo + (i + 1/2) d that fit inside [lo, hi] (a tolerance keeps exact fits).
  for (int a = 0; a < dims; ++a) n[a] = std::max<int64_t>(0, int64_t(std::floor((hi[size_t(a)] - lo[size_t(a)]) / d + 1e-9)));
  for (int64_t k = 0; k < n[2]; ++k)
    for (int64_t j = 0; j < n[1]; ++j)
      for (int64_t i = 0; i < n[0]; ++i) {
        std::array<double, 3> x{lo[0] + (double(i) + 0.5) * d, lo[1] + (double(j) + 0.5) * d,
                                dims == 3 ? lo[2] + (double(k) + 0.5) * d : 0.0};
        if (sh.kind == ShapeSpec::Kind::sphere) {
          double r2 = 0.0;
          for (int a = 0; a < dims; ++a) r2 += (x[size_t(a)] - sh.center[size_t(a)]) * (x[size_t(a)] - sh.center[size_t(a)]);
          if (r2 > sh.radius * sh.radius) continue;
        } else if (sh.hollow) {
          bool inside = true;
          for (int a = 0; a < dims; ++a)
            inside = inside && x[size_t(a)] > sh.min[size_t(a)] && x[size_t(a)] < sh.max[size_t(a)];
          if (inside) continue;
          if (sh.open_top && x[1] > sh.max[1]) continue;
        }
        if (in_cut(sh, x, dims)) continue;
        out.push_back(x);
      }
  return out;
}

namespace {
// A behavior with a per-cluster pass (rigid) makes one body of each set that carries it: a body of one particle has
// no orientation.
void check_cluster_size(const SceneSpec& scene, const SetSpec& ss, size_t particles) {
  if (particles >= 2) return;
  for (const auto& u : ss.behaviors)
    for (const auto& bs : scene.behaviors) {
      if (bs.name != u.name || !bs.loaded) continue;
      const usph_behavior_desc& d = bs.loaded->desc;
      for (uint32_t p = 0; p < d.pass_count; ++p)
        if (d.passes[p].kind == USPH_PASS_CLUSTER)
          throw SceneError(scene.file.string() + ":" + std::to_string(ss.shape.pos.line) + ":" +
                           std::to_string(ss.shape.pos.column) + ": error: set '" + ss.name + "' carries '" +
                           bs.name + "' (plugin '" + d.id + "': one body per set) but its shape holds " +
                           std::to_string(particles) + " particle at particle_spacing " +
                           std::to_string(scene.spacing) + " m (expected at least 2: a larger shape or a finer spacing)");
    }
}
}  // namespace

std::unique_ptr<core::Simulation> build_simulation(const SceneSpec& scene) {
  core::SimulationSettings s;
  s.dimensions = scene.dimensions;
  s.spacing = scene.spacing;
  s.support_factor = scene.support_factor;
  s.kernel = scene.kernel;
  s.max_dt = scene.max_dt;
  s.min_dt = scene.min_dt;
  s.cfl = scene.cfl;
  s.max_speed = scene.max_speed;
  s.max_rejected_share = scene.max_rejected_share;
  s.check_passes = scene.check_passes;
  s.check_writes = scene.check_writes;
  s.period_min = scene.period_min;
  s.period_length = scene.period_length;
  auto sim = std::make_unique<core::Simulation>(s);
  std::vector<int> instance_of(scene.behaviors.size());
  std::map<int, int> instances_per_call;
  for (size_t b = 0; b < scene.behaviors.size(); ++b) {
    const BehaviorSpec& bs = scene.behaviors[b];
    const int call = sim->add_behavior(&bs.loaded->desc, bs.loaded->file.string());
    if (++instances_per_call[call] > 64)
      throw SceneError(scene.file.string() + ":" + std::to_string(bs.pos.line) + ":" + std::to_string(bs.pos.column) +
                       ": error: behavior '" + bs.name + "' is the 65th instance of plugin behavior '" +
                       bs.loaded->desc.id + "' (expected at most 64 per scene: merge instances with equal properties)");
    instance_of[b] = sim->add_instance(bs.name, call, bs.values);
    for (size_t k = 0; k < bs.tracks.size(); ++k)
      if (bs.tracks[k]) sim->set_property_track(instance_of[b], uint32_t(k), *bs.tracks[k]);
  }
  check_particle_budget(scene);
  check_grid_extent(scene);
  std::vector<int> set_index(scene.sets.size());
  OccupiedSpace occupied(scene.spacing);
  for (size_t k = 0; k < scene.sets.size(); ++k) {
    const SetSpec& ss = scene.sets[k];
    set_index[k] = sim->add_set(ss.name, ss.boundary, ss.density);
    for (const auto& u : ss.behaviors)
      for (size_t b = 0; b < scene.behaviors.size(); ++b)
        if (scene.behaviors[b].name == u.name) sim->use(set_index[k], instance_of[b], u.weight, u.track);
    if (!ss.has_shape) continue;
    const auto sampled = sample_shape(ss.shape, scene.dimensions, scene.spacing);
    const std::string at = scene.file.string() + ":" + std::to_string(ss.shape.pos.line) + ":" +
                           std::to_string(ss.shape.pos.column) + ": error: ";
    if (sampled.empty())
      throw SceneError(at + "the shape of set '" + ss.name + "' holds no particle at particle_spacing " +
                       std::to_string(scene.spacing) + " m" +
                       (ss.shape.cuts.empty() ? "" : " (its 'cut' leaves out every point)"));
    const auto points = ss.overlaps ? sampled : occupied.keep_free(sampled);
    if (points.empty())
      throw SceneError(at + "the shape of set '" + ss.name + "' lies wholly inside earlier sets (a set keeps only the "
                       "points of its shape that earlier sets do not hold)");
    check_cluster_size(scene, ss, points.size());
    sim->add_particles(set_index[k], points, initial_velocities(scene, ss, points), pin_flags(scene, ss, points));
    if (ss.pinned && std::isfinite(ss.pinned->until)) sim->release_pins_at(set_index[k], ss.pinned->until);
    if (ss.kinematic && ss.kinematic->skin)
      add_skinned_kinematic(*sim, set_index[k], ss.shape, *ss.kinematic, scene.dimensions, points);
    else if (ss.kinematic)
      add_kinematic(*sim, set_index[k], *ss.kinematic, scene.dimensions);
  }
  add_emitters(scene, *sim, set_index);
  for (size_t k = 0; k < scene.sets.size(); ++k) {
    const auto& w = scene.sets[k].interacts_with;
    if (!w) continue;
    for (size_t o = 0; o < scene.sets.size(); ++o)
      if (std::find(w->begin(), w->end(), scene.sets[o].name) == w->end()) sim->set_interaction(int(k), int(o), false);
  }
  return sim;
}

}  // namespace usph::host
