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
    if (out.back().uses('t'))
      p.fail(e, "velocity expression '" + e.Scalar() + "' uses t: an initial velocity is a function of x, y, z (t is for "
                "'kinematic' motions)");
    if (dims == 2 && out.back().uses('z'))
      p.fail(e, "velocity expression '" + e.Scalar() + "' uses z, which is not a coordinate of a 2D scene");
  }
  return out;
}

// `box: {min, max}` or a sequence of them, for `pinned` and `kinematic`.
std::vector<PinSpec::Box> parse_boxes(const Parser& p, const YAML::Node& b, int dims, const std::string& of) {
  if (b.IsSequence() && b.size() == 0) p.fail(b, "expected a box {min, max} or a sequence of them for 'box' of " + of + ", got an empty sequence");
  std::vector<PinSpec::Box> boxes;
  for (const YAML::Node& one : b.IsSequence() ? std::vector<YAML::Node>(b.begin(), b.end()) : std::vector<YAML::Node>{b}) {
    p.expect_map(one, "'box'");
    p.check_keys(one, {"min", "max"}, "'box' of " + of);
    PinSpec::Box box{p.vec(p.required(one, "min", "'box'"), "min", dims), p.vec(p.required(one, "max", "'box'"), "max", dims)};
    for (int a = 0; a < dims; ++a)
      if (!(box.max[size_t(a)] >= box.min[size_t(a)]))
        p.fail(one["max"], "box 'max' of " + of + " must not be below 'min' (axis " + std::string(1, char('x' + a)) + ")");
    boxes.push_back(box);
  }
  return boxes;
}

// One expression in t alone (a kinematic motion's angle or offset).
Expression time_expression(const Parser& p, const YAML::Node& e, const std::string& key) {
  if (!e.IsScalar()) p.fail(e, "expected an expression in t for '" + key + "', got " + Parser::describe(e));
  Expression ex = [&] {
    try {
      return Expression::parse(e.Scalar());
    } catch (const ExpressionError& err) {
      throw SceneError(p.file + ":" + std::to_string(e.Mark().line + 1) + ":" + std::to_string(text_column(e, err.column() - 1)) +
                       ": error: '" + key + "' expression '" + e.Scalar() + "': " + err.what());
    }
  }();
  for (char v : {'x', 'y', 'z'})
    if (ex.uses(v))
      p.fail(e, "'" + key + "' expression '" + e.Scalar() + "' uses " + std::string(1, v) + ": a kinematic motion is a "
                "function of the time t alone");
  return ex;
}

KinematicSpec parse_kinematic(const Parser& p, const YAML::Node& n, int dims) {
  p.expect_map(n, "'kinematic'");
  p.check_keys(n, dims == 3 ? std::vector<std::string>{"center", "axis", "angle", "offset", "box", "skin"}
                            : std::vector<std::string>{"center", "angle", "offset", "box"},
               dims == 3 ? "'kinematic'" : "'kinematic' (2D: the rotation is about z, no 'axis')");
  KinematicSpec k;
  k.pos = Parser::pos(n);
  if (n["center"]) k.center = p.vec(n["center"], "center", dims);
  if (n["axis"]) {
    k.axis = p.vec(n["axis"], "axis", dims);
    const double len = std::sqrt(k.axis[0] * k.axis[0] + k.axis[1] * k.axis[1] + k.axis[2] * k.axis[2]);
    if (!(len > 0.0)) p.fail(n["axis"], "kinematic 'axis' is the zero vector: expected the direction to turn about");
    for (double& c : k.axis) c /= len;
  }
  if (n["angle"]) k.angle = time_expression(p, n["angle"], "angle");
  if (const YAML::Node o = n["offset"]) {
    if (!o.IsSequence() || int(o.size()) != dims)
      p.fail(o, "expected a sequence of " + std::to_string(dims) + " expressions in t for 'offset', got " +
                    (o.IsSequence() ? "a sequence of " + std::to_string(o.size()) : Parser::describe(o)));
    for (int a = 0; a < dims; ++a) k.offset.push_back(time_expression(p, o[a], "offset"));
  }
  if (n["skin"]) k.skin = p.boolean(n["skin"], "skin");
  if (!k.angle && k.offset.empty() && !k.skin)
    p.fail(n, "a kinematic motion needs an 'angle' or an 'offset' (expressions in t), or 'skin: true'");
  if (n["box"]) k.boxes = parse_boxes(p, n["box"], dims, "'kinematic'");
  return k;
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
  pin.boxes = parse_boxes(p, b, dims, "'pinned'");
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
  if (const YAML::Node k = n["kinematic"]) set.kinematic = parse_kinematic(p, k, dims);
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

namespace {
bool in_boxes(const std::vector<PinSpec::Box>& boxes, const std::array<double, 3>& x, int dims) {
  for (const PinSpec::Box& box : boxes) {
    bool in = true;
    for (int a = 0; a < dims; ++a) in = in && x[size_t(a)] >= box.min[size_t(a)] && x[size_t(a)] <= box.max[size_t(a)];
    if (in) return true;
  }
  return false;
}
}  // namespace

void rigid_motion_at(const KinematicSpec& k, int dims, double t, double* R, double* T) {
  // Rodrigues: R = cos a I + sin a [n]x + (1 - cos a) n n^T about the unit axis n (z in 2D).
  const std::array<double, 3> n = dims == 3 ? k.axis : std::array<double, 3>{0.0, 0.0, 1.0};
  const double a = k.angle ? k.angle->evaluate(0.0, 0.0, 0.0, t) : 0.0, c = std::cos(a), s = std::sin(a);
  const double cross[3][3] = {{0.0, -n[2], n[1]}, {n[2], 0.0, -n[0]}, {-n[1], n[0], 0.0}};
  for (int r = 0; r < 3; ++r)
    for (int q = 0; q < 3; ++q) R[3 * r + q] = (r == q ? c : 0.0) + s * cross[r][q] + (1.0 - c) * n[size_t(r)] * n[size_t(q)];
  for (int a2 = 0; a2 < 3; ++a2) T[a2] = a2 < dims && !k.offset.empty() ? k.offset[size_t(a2)].evaluate(0.0, 0.0, 0.0, t) : 0.0;
}

void add_kinematic(core::Simulation& sim, int set, const KinematicSpec& k, int dims) {
  sim.set_kinematic(set, k.center, [k, dims](double t, double* R, double* T) { rigid_motion_at(k, dims, t, R, T); });
}

std::vector<uint8_t> pin_flags(const SceneSpec& scene, const SetSpec& set,
                               const std::vector<std::array<double, 3>>& points) {
  if (!set.pinned && !set.kinematic) return {};
  std::vector<uint8_t> flags(points.size(), 0);
  if (set.pinned) {
    const PinSpec& pin = *set.pinned;
    size_t count = 0;
    for (size_t k = 0; k < points.size(); ++k) {
      const bool inside = !pin.region || in_boxes(pin.boxes, points[k], scene.dimensions);
      flags[k] = inside ? 1 : 0;
      count += inside ? 1 : 0;
    }
    if (count == 0)
      throw SceneError(at(scene, pin.pos) + "the pinned box of set '" + set.name +
                       "' holds none of its particles (expected a box over part of the set's shape)");
  }
  if (set.kinematic) {
    const KinematicSpec& kin = *set.kinematic;
    size_t count = 0;
    for (size_t k = 0; k < points.size(); ++k)
      if (kin.boxes.empty() || in_boxes(kin.boxes, points[k], scene.dimensions)) flags[k] = 2, ++count;
    if (count == 0)
      throw SceneError(at(scene, kin.pos) + "the kinematic box of set '" + set.name +
                       "' holds none of its particles (expected a box over part of the set's shape)");
  }
  return flags;
}

}  // namespace usph::host
