// The scene parser's checks: every YAML value read through one of these fails with file:line:column and what
// was expected. Internal to the host (scene.cpp, set_motion.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "plugin_loader.hpp"
#include "scene.hpp"

namespace usph::host {

struct Parser {
  std::string file;

  std::string where(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    if (m.line < 0) return file + ": error: ";
    return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": error: ";
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& msg) const { throw SceneError(where(n) + msg); }

  static SourcePos pos(const YAML::Node& n) {
    const YAML::Mark m = n.Mark();
    return m.line < 0 ? SourcePos{} : SourcePos{m.line + 1, m.column + 1};
  }

  static std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  }

  // Every key of `map` must be in `allowed`; an unknown one fails with a did-you-mean.
  void check_keys(const YAML::Node& map, const std::vector<std::string>& allowed, const std::string& in) const {
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string msg = "unknown key '" + key + "' in " + in;
      if (const std::string near = closest_name(key, allowed); !near.empty()) msg += "; did you mean '" + near + "'?";
      msg += " (expected one of: " + joined(allowed) + ")";
      fail(it->first, msg);
    }
  }

  void expect_map(const YAML::Node& n, const std::string& what) const {
    if (!n.IsMap()) fail(n, "expected a mapping for " + what + ", got " + describe(n));
  }

  static std::string describe(const YAML::Node& n) {
    if (n.IsNull()) return "nothing";
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a sequence";
    if (n.IsMap()) return "a mapping";
    return "an undefined value";
  }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, "expected a number for '" + key + "', got " + describe(n));
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) fail(n, "expected a finite number for '" + key + "', got '" + n.Scalar() + "'");
      return v;
    } catch (const YAML::BadConversion&) {
      fail(n, "expected a number for '" + key + "', got '" + n.Scalar() + "'");
    }
  }

  double number_in(const YAML::Node& n, const std::string& key, double lo, double hi, bool lo_open,
                   const std::string& expected) const {
    const double v = number(n, key);
    if (v < lo || v > hi || (lo_open && v == lo))
      fail(n, "'" + key + "' = " + n.Scalar() + " is out of range: expected " + expected);
    return v;
  }

  bool boolean(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, "expected true or false for '" + key + "', got " + describe(n));
    try {
      return n.as<bool>();
    } catch (const YAML::BadConversion&) {
      fail(n, "expected true or false for '" + key + "', got '" + n.Scalar() + "'");
    }
  }

  std::string string(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, "expected a string for '" + key + "', got " + describe(n));
    return n.Scalar();
  }

  std::array<double, 3> vec(const YAML::Node& n, const std::string& key, int dims) const {
    if (!n.IsSequence() || int(n.size()) != dims)
      fail(n, "expected a sequence of " + std::to_string(dims) + " numbers for '" + key + "', got " +
                  (n.IsSequence() ? "a sequence of " + std::to_string(n.size()) : describe(n)));
    std::array<double, 3> v{};
    for (int a = 0; a < dims; ++a) v[size_t(a)] = number(n[a], key);
    return v;
  }

  // A keyframe track: `keys` is [[driver value, value], ...] with increasing driver values; `check` validates
  // each value. Options in `map`: driver (time or a channel), interpolation (linear, step, smooth).
  template <class Check>
  core::Track track(const YAML::Node& keys, const YAML::Node& map, const std::string& key, Check&& check) const {
    core::Track t;
    if (!keys.IsSequence() || keys.size() == 0)
      fail(keys, "expected a track [[driver value, value], ...] for '" + key + "', got " + describe(keys));
    for (size_t k = 0; k < keys.size(); ++k) {
      const YAML::Node e = keys[k];
      if (!e.IsSequence() || e.size() != 2)
        fail(e, "expected a key [driver value, value] in the track of '" + key + "', got " + describe(e));
      const double x = number(e[0], key), v = number(e[1], key);
      check(e[1], v);
      if (!t.keys.empty() && !(x > t.keys.back().first))
        fail(e[0], "track keys of '" + key + "' must have increasing driver values (" + e[0].Scalar() + " after " +
                       std::to_string(t.keys.back().first) + ")");
      t.keys.emplace_back(x, v);
    }
    if (const YAML::Node d = map["driver"]) t.driver = string(d, "driver");
    if (const YAML::Node in = map["interpolation"]) {
      const std::string name = string(in, "interpolation");
      if (name == "linear") t.interpolation = core::Interpolation::linear;
      else if (name == "step") t.interpolation = core::Interpolation::step;
      else if (name == "smooth") t.interpolation = core::Interpolation::smooth;
      else {
        std::string msg = "unknown interpolation '" + name + "'";
        if (auto near = closest_name(name, {"linear", "step", "smooth"}); !near.empty()) msg += "; did you mean '" + near + "'?";
        fail(in, msg + " (expected linear, step or smooth)");
      }
    }
    t.origin = where(map["driver"] ? map["driver"] : keys);
    return t;
  }

  const YAML::Node required(const YAML::Node& map, const std::string& key, const std::string& in) const {
    const YAML::Node n = map[key];
    if (!n) fail(map, "missing required key '" + key + "' in " + in);
    return n;
  }
};

// A `shape` mapping: box, sphere or sheet (scene.cpp).
ShapeSpec parse_shape(const Parser& p, const YAML::Node& shape_node, int dims);

// `shape: {sheet: ...}` into sh (sheet_shape.cpp).
void parse_sheet(const Parser& p, const YAML::Node& sheet_node, int dims, ShapeSpec& sh);
// `shape: {tube: {center, axis, radius, height}}`: the open side of a cylinder, one particle thick (sheet_shape.cpp).
void parse_tube(const Parser& p, const YAML::Node& tube_node, int dims, ShapeSpec& sh);

// `emit` of a set (emitter_spec.cpp); names are checked by check_emitters once every set is parsed.
EmitSpec parse_emit(const Parser& p, const YAML::Node& emit_node, int dims);
void check_emitters(const Parser& p, const YAML::Node& sets_node, const SceneSpec& scene);
// Hands each set's emitter to the simulation (after its sets are added; set_index: the simulation's index of each).
void add_emitters(const SceneSpec& scene, core::Simulation& sim, const std::vector<int>& set_index);

// A set's kinematic motion handed to the simulation (set_motion.cpp).
void add_kinematic(core::Simulation& sim, int set, const KinematicSpec& k, int dims);
// The kinematic's rigid motion at t: R (3x3, row-major, about k.axis; z in 2D) and T (the offset).
void rigid_motion_at(const KinematicSpec& k, int dims, double t, double* R, double* T);

// `velocity` and `pinned` of a set (set_motion.cpp).
void parse_set_motion(const Parser& p, const YAML::Node& set_node, SetSpec& set, int dims);

}  // namespace usph::host
