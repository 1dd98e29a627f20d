// The sheet shape, `shape: {sheet: {origin, u, v, size}}`: a rectangle of particles at the spacing in 3D (a line in 2D),
// for cloth. Points origin + i d u + j d v for 0 <= i d <= size_u, 0 <= j d <= size_v, u and v unit vectors with v
// made orthogonal to u, so a sheet 1 m wide at d = 0.01 m holds 101 particles across (both edges included).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scene_parser.hpp"

namespace usph::host {

namespace {

double norm(const std::array<double, 3>& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// A direction given in the scene, as a unit vector; a zero vector is an error at its node.
std::array<double, 3> direction(const Parser& p, const YAML::Node& n, const std::string& key, int dims) {
  std::array<double, 3> v = p.vec(n, key, dims);
  const double len = norm(v);
  if (!(len > 0.0)) p.fail(n, "sheet direction '" + key + "' is the zero vector: expected a direction along the sheet");
  for (double& c : v) c /= len;
  return v;
}

// Points along one side: floor(size / d) + 1 with a tolerance that keeps exact fits.
int64_t side_points(double size, double d) { return int64_t(std::floor(size / d + 1e-9)) + 1; }

}  // namespace

void parse_sheet(const Parser& p, const YAML::Node& n, int dims, ShapeSpec& sh) {
  p.expect_map(n, "'sheet'");
  p.check_keys(n, dims == 3 ? std::vector<std::string>{"origin", "u", "v", "size"} : std::vector<std::string>{"origin", "u", "size"},
               dims == 3 ? "'sheet'" : "'sheet' (a line in a 2D scene: no 'v')");
  sh.kind = ShapeSpec::Kind::sheet;
  sh.origin = p.vec(p.required(n, "origin", "'sheet'"), "origin", dims);
  sh.u = n["u"] ? direction(p, n["u"], "u", dims) : std::array<double, 3>{1.0, 0.0, 0.0};
  sh.v = {0.0, 0.0, dims == 3 ? 1.0 : 0.0};
  if (dims == 3 && n["v"]) sh.v = direction(p, n["v"], "v", dims);
  const YAML::Node size = p.required(n, "size", "'sheet'");
  if (dims == 2 && size.IsScalar()) {
    sh.size = {p.number(size, "size"), 0.0};
  } else {
    const auto s = p.vec(size, "size", dims - 1);
    sh.size = {s[0], dims == 3 ? s[1] : 0.0};
  }
  for (int k = 0; k < dims - 1; ++k)
    if (!(sh.size[size_t(k)] > 0.0)) {
      char got[32];
      std::snprintf(got, sizeof got, "%g", sh.size[size_t(k)]);
      p.fail(size, std::string("a sheet needs a size > 0 along ") + (k == 0 ? "u" : "v") + " (got " + got +
                       " m): a sheet of zero extent holds no cloth");
    }
  if (dims == 3) {
    // Gram-Schmidt: v loses its part along u; a v (nearly) parallel to u spans no rectangle.
    const double along = sh.u[0] * sh.v[0] + sh.u[1] * sh.v[1] + sh.u[2] * sh.v[2];
    for (int a = 0; a < 3; ++a) sh.v[size_t(a)] -= along * sh.u[size_t(a)];
    const double len = norm(sh.v);
    if (len < 1e-6) p.fail(n["v"] ? n["v"] : n, "sheet directions 'u' and 'v' are parallel: expected two directions spanning the sheet (default v = [0, 0, 1])");
    for (double& c : sh.v) c /= len;
  }
  // The bounding box, for the grid-extent check.
  for (int a = 0; a < dims; ++a) {
    const double ends[2] = {sh.size[0] * sh.u[size_t(a)], sh.size[1] * sh.v[size_t(a)]};
    sh.min[size_t(a)] = sh.max[size_t(a)] = sh.origin[size_t(a)];
    for (double e : ends) (e < 0.0 ? sh.min : sh.max)[size_t(a)] += e;
  }
}

void parse_tube(const Parser& p, const YAML::Node& n, int dims, ShapeSpec& sh) {
  if (dims != 3) p.fail(n, "a tube is a 3D shape (a 2D scene's cloth is a line: use 'sheet')");
  p.expect_map(n, "'tube'");
  p.check_keys(n, {"center", "axis", "radius", "height"}, "'tube'");
  sh.kind = ShapeSpec::Kind::tube;
  sh.origin = p.vec(p.required(n, "center", "'tube'"), "center", 3);
  sh.u = n["axis"] ? direction(p, n["axis"], "axis", 3) : std::array<double, 3>{0.0, 1.0, 0.0};
  sh.radius = p.number_in(p.required(n, "radius", "'tube'"), "radius", 0.0, 1e6, true, "a radius in metres > 0");
  sh.size = {p.number_in(p.required(n, "height", "'tube'"), "height", 0.0, 1e6, true, "a height in metres > 0"), 0.0};
  for (int a = 0; a < 3; ++a) {
    const double reach = sh.radius + sh.size[0] * std::abs(sh.u[size_t(a)]);
    sh.min[size_t(a)] = sh.origin[size_t(a)] - reach, sh.max[size_t(a)] = sh.origin[size_t(a)] + reach;
  }
}

namespace {
// A tube's points: rings one spacing apart up the axis from the base centre, each of round(2 pi r / d) points.
std::vector<std::array<double, 3>> sample_tube(const ShapeSpec& sh, double d) {
  const std::array<double, 3>& a = sh.u;
  // Two unit vectors across the axis.
  std::array<double, 3> e1 = std::abs(a[0]) < 0.9 ? std::array<double, 3>{1.0, 0.0, 0.0} : std::array<double, 3>{0.0, 1.0, 0.0};
  const double along = e1[0] * a[0] + e1[1] * a[1] + e1[2] * a[2];
  for (int k = 0; k < 3; ++k) e1[size_t(k)] -= along * a[size_t(k)];
  const double l1 = norm(e1);
  for (double& c : e1) c /= l1;
  const std::array<double, 3> e2{a[1] * e1[2] - a[2] * e1[1], a[2] * e1[0] - a[0] * e1[2], a[0] * e1[1] - a[1] * e1[0]};
  const int64_t around = std::max<int64_t>(3, std::llround(2.0 * M_PI * sh.radius / d));
  std::vector<std::array<double, 3>> out;
  for (int64_t j = 0; j < side_points(sh.size[0], d); ++j)
    for (int64_t i = 0; i < around; ++i) {
      const double phi = 2.0 * M_PI * double(i) / double(around), c = std::cos(phi) * sh.radius, s = std::sin(phi) * sh.radius;
      std::array<double, 3> x{};
      for (int k = 0; k < 3; ++k) x[size_t(k)] = sh.origin[size_t(k)] + double(j) * d * a[size_t(k)] + c * e1[size_t(k)] + s * e2[size_t(k)];
      out.push_back(x);
    }
  return out;
}
}  // namespace

std::vector<std::array<double, 3>> sample_sheet(const ShapeSpec& sh, int dims, double d) {
  if (sh.kind == ShapeSpec::Kind::tube) return sample_tube(sh, d);
  std::vector<std::array<double, 3>> out;
  const int64_t nu = side_points(sh.size[0], d), nv = dims == 3 ? side_points(sh.size[1], d) : 1;
  out.reserve(size_t(nu * nv));
  for (int64_t j = 0; j < nv; ++j)
    for (int64_t i = 0; i < nu; ++i) {
      std::array<double, 3> x{};
      for (int a = 0; a < dims; ++a)
        x[size_t(a)] = sh.origin[size_t(a)] + double(i) * d * sh.u[size_t(a)] + double(j) * d * sh.v[size_t(a)];
      out.push_back(x);
    }
  return out;
}

double sheet_particle_bound(const ShapeSpec& sh, int dims, double d) {
  if (sh.kind == ShapeSpec::Kind::tube)
    return double(side_points(sh.size[0], d)) * double(std::max<int64_t>(3, std::llround(2.0 * M_PI * sh.radius / d)));
  return double(side_points(sh.size[0], d)) * (dims == 3 ? double(side_points(sh.size[1], d)) : 1.0);
}

}  // namespace usph::host
