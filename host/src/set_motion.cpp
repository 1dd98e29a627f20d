// A set's initial velocity (a constant or expressions in x, y, z) and its pinned particles.
#include <cmath>
#include <cstdio>

#include "scene_parser.hpp"

namespace usph::host {

namespace {

// Column of character `offset` (0-based) of a scalar's text: quoted scalars start one column after the quote.
int text_column(const YAML::Node& n, int offset) {
  const bool quoted = n.Tag() == "!";
  return n.Mark().column + 1 + (quoted ? 1 : 0) + offset;
}

std::vector<Expression> parse_expressions(const Parser& p, const YAML::Node& list, int dims) {
  if (!list.IsSequence() || int(list.size()) != dims)
    p.fail(list, "expected a sequence of " + std::to_string(dims) + " expressions (one per axis) for 'expression', got " +
                     (list.IsSequence() ? "a sequence of " + std::to_string(list.size()) : Parser::describe(list)));
  std::vector<Expression> out;
  for (int a = 0; a < dims; ++a) {
    const YAML::Node e = list[a];
    if (!e.IsScalar()) p.fail(e, "expected an expression in x, y, z for 'expression', got " + Parser::describe(e));
    try {
      out.push_back(Expression::parse(e.Scalar()));
    } catch (const ExpressionError& err) {
      throw SceneError(p.file + ":" + std::to_string(e.Mark().line + 1) + ":" +
                       std::to_string(text_column(e, err.column() - 1)) + ": error: velocity expression '" +
                       e.Scalar() + "': " + err.what());
    }
    if (dims == 2 && out.back().uses('z'))
      p.fail(e, "velocity expression '" + e.Scalar() + "' uses z, which is not a coordinate of a 2D scene");
  }
  return out;
}

PinSpec parse_pin_region(const Parser& p, const YAML::Node& n, int dims) {
  p.expect_map(n, "'pinned'");
  p.check_keys(n, {"box", "until"}, "'pinned'");
  PinSpec pin;
  if (const YAML::Node u = n["until"]) pin.until = p.number_in(u, "until", 0.0, 1e300, false, "a time in s (>= 0)");
  const YAML::Node b = n["box"];
  if (!b) {
    if (!n["until"]) p.fail(n, "expected 'box' and/or 'until' in 'pinned'");
    return pin;
  }
  pin.region = true;
  if (b.IsSequence() && b.size() == 0) p.fail(b, "expected a box {min, max} or a sequence of them for 'box' of 'pinned', got an empty sequence");
  for (const YAML::Node& one : b.IsSequence() ? std::vector<YAML::Node>(b.begin(), b.end()) : std::vector<YAML::Node>{b}) {
    p.expect_map(one, "'box'");
    p.check_keys(one, {"min", "max"}, "'box' of 'pinned'");
    PinSpec::Box box{p.vec(p.required(one, "min", "'box'"), "min", dims), p.vec(p.required(one, "max", "'box'"), "max", dims)};
    for (int a = 0; a < dims; ++a)
      if (!(box.max[size_t(a)] >= box.min[size_t(a)]))
        p.fail(one["max"], "pinned box 'max' must not be below 'min' (axis " + std::string(1, char('x' + a)) + ")");
    pin.boxes.push_back(box);
  }
  return pin;
}

std::string at(const SceneSpec& scene, const SourcePos& pos) {
  return scene.file.string() + ":" + std::to_string(pos.line) + ":" + std::to_string(pos.column) + ": error: ";
}

}  // namespace

void parse_set_motion(const Parser& p, const YAML::Node& n, SetSpec& set, int dims) {
  if (const YAML::Node v = n["velocity"]) {
    set.velocity.pos = Parser::pos(v);
    if (v.IsMap()) {
      p.check_keys(v, {"expression"}, "'velocity'");
      set.velocity.expressions = parse_expressions(p, p.required(v, "expression", "'velocity'"), dims);
    } else if (v.IsSequence()) {
      set.velocity.constant = p.vec(v, "velocity", dims);
    } else {
      p.fail(v, "expected [vx, vy" + std::string(dims == 3 ? ", vz" : "") +
                    "] in m/s or {expression: [...]} for 'velocity', got " + Parser::describe(v));
    }
  }
  if (const YAML::Node pin = n["pinned"]) {
    if (pin.IsScalar()) {
      if (p.boolean(pin, "pinned")) set.pinned = PinSpec{};
    } else {
      set.pinned = parse_pin_region(p, pin, dims);
    }
    if (set.pinned) set.pinned->pos = Parser::pos(pin);
  }
}

std::vector<std::array<double, 3>> initial_velocities(const SceneSpec& scene, const SetSpec& set,
                                                      const std::vector<std::array<double, 3>>& points) {
  const VelocitySpec& vs = set.velocity;
  std::vector<std::array<double, 3>> out(points.size(), vs.constant);
  if (vs.expressions.empty()) return out;
  for (size_t k = 0; k < points.size(); ++k) {
    const auto& x = points[k];
    for (size_t a = 0; a < vs.expressions.size(); ++a) {
      const double v = vs.expressions[a].evaluate(x[0], x[1], x[2]);
      if (!std::isfinite(v)) {
        char msg[160];
        std::snprintf(msg, sizeof msg, "' gives %g at the particle (%g, %g, %g) of set '", v, x[0], x[1], x[2]);
        throw SceneError(at(scene, vs.pos) + "velocity expression '" + vs.expressions[a].text() + msg + set.name +
                         "' (expected a finite velocity in m/s)");
      }
      out[k][a] = v;
    }
  }
  return out;
}

std::vector<uint8_t> pin_flags(const SceneSpec& scene, const SetSpec& set,
                               const std::vector<std::array<double, 3>>& points) {
  if (!set.pinned) return {};
  const PinSpec& pin = *set.pinned;
  std::vector<uint8_t> flags(points.size(), pin.region ? 0 : 1);
  if (!pin.region) return flags;
  size_t count = 0;
  for (size_t k = 0; k < points.size(); ++k) {
    bool inside = false;
    for (const PinSpec::Box& box : pin.boxes) {
      bool in_box = true;
      for (int a = 0; a < scene.dimensions; ++a)
        in_box = in_box && points[k][size_t(a)] >= box.min[size_t(a)] && points[k][size_t(a)] <= box.max[size_t(a)];
      inside = inside || in_box;
    }
    flags[k] = inside ? 1 : 0;
    count += inside ? 1 : 0;
  }
  if (count == 0)
    throw SceneError(at(scene, pin.pos) + "the pinned box of set '" + set.name +
                     "' holds none of its particles (expected a box over part of the set's shape)");
  return flags;
}

}  // namespace usph::host
