#include "splat_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace usph::render {

const Rgb background = {250, 250, 250}, boundary_grey = {170, 170, 175}, text_colour = {20, 20, 20};

namespace {

using V3 = std::array<double, 3>;
V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 add(const V3& a, const V3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V3 mul(const V3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 cross(const V3& a, const V3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
V3 unit(const V3& a) {
  const double n = std::sqrt(dot(a, a));
  return n > 0 ? mul(a, 1.0 / n) : V3{0, 0, 0};
}

// Camera axes from a viewing direction and an up hint (the hint replaced when parallel to the view).
void set_axes(Camera& c, const V3& forward, V3 up_hint) {
  c.forward = unit(forward);
  if (std::abs(dot(unit(up_hint), c.forward)) > 0.999) up_hint = std::abs(c.forward[2]) < 0.9 ? V3{0, 0, 1} : V3{0, 1, 0};
  c.right = unit(cross(c.forward, up_hint));
  c.up = cross(c.right, c.forward);
}

// The viridis map at nine stops (matplotlib's viridis, sampled), linearly interpolated.
constexpr double stops[9][3] = {{68, 1, 84},    {71, 44, 122},   {59, 81, 139},  {44, 113, 142}, {33, 144, 141},
                                {39, 173, 129}, {92, 200, 99},   {170, 220, 50}, {253, 231, 37}};

const int bar_margin = 110;

// Whether the box wall holding p (the axis of p's largest offset from the centre, scaled by the half size)
// faces away from the camera, so the camera sees its inside.
bool faces_away(const V3& p, const Bounds& walls, const Camera& cam) {
  int axis = 0;
  double best = -1.0;
  for (int a = 0; a < 3; ++a) {
    const double half = 0.5 * (walls.hi[size_t(a)] - walls.lo[size_t(a)]);
    const double off = half > 0 ? std::abs(p[size_t(a)] - 0.5 * (walls.lo[size_t(a)] + walls.hi[size_t(a)])) / half : 0.0;
    if (off > best) best = off, axis = a;
  }
  V3 normal{0, 0, 0};
  normal[size_t(axis)] = p[size_t(axis)] > 0.5 * (walls.lo[size_t(axis)] + walls.hi[size_t(axis)]) ? 1.0 : -1.0;
  const V3 to_eye = cam.orthographic ? mul(cam.forward, -1.0) : sub(cam.eye, p);
  return dot(normal, to_eye) < 0.0;
}  // pixels right of the plot for the colour bar and its labels

}  // namespace

std::array<double, 3> Camera::project(const std::array<double, 3>& p) const {
  const V3 d = sub(p, eye);
  const double x = dot(d, right), y = dot(d, up), z = dot(d, forward);
  if (orthographic) return {cx + scale * x, cy - scale * y, z};
  if (z <= 0) return {0, 0, z};
  return {cx + focal * x / z, cy - focal * y / z, z};
}

int plot_width(int width) { return std::max(16, width - bar_margin); }

Camera fit_camera(int dimensions, const Bounds& b, int pw, int height, const std::array<double, 3>& up_dir) {
  Camera c;
  const V3 centre = mul(add(b.lo, b.hi), 0.5), size = sub(b.hi, b.lo);
  const double margin = 0.92;
  if (dimensions == 2) {
    c.orthographic = true;
    c.eye = {centre[0], centre[1], 1.0};
    set_axes(c, {0, 0, -1}, {0, 1, 0});
    c.scale = margin * std::min(pw / std::max(size[0], 1e-9), height / std::max(size[1], 1e-9));
    c.cx = pw * 0.5, c.cy = height * 0.5;
    return c;
  }
  // The horizontal axes: the two world axes least aligned with up; the view runs along the thinner one.
  const V3 up = unit(up_dir);
  int vertical = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(up[size_t(a)]) > std::abs(up[size_t(vertical)])) vertical = a;
  int h1 = (vertical + 1) % 3, h2 = (vertical + 2) % 3;
  if (size[size_t(h1)] > size[size_t(h2)]) std::swap(h1, h2);  // h1: the thinner horizontal axis
  V3 along{0, 0, 0}, across{0, 0, 0};
  along[size_t(h1)] = 1.0;
  across[size_t(h2)] = 1.0;
  const double az = 25.0 * std::numbers::pi / 180.0, el = 25.0 * std::numbers::pi / 180.0;
  const V3 from = unit(add(mul(add(mul(along, std::cos(az)), mul(across, std::sin(az))), std::cos(el)), mul(up, std::sin(el))));
  const double fov = 35.0 * std::numbers::pi / 180.0;
  const double radius = 0.5 * std::sqrt(dot(size, size));
  // Far enough that the bounding sphere fits the shorter image side.
  const double half = std::tan(0.5 * fov) * std::min(1.0, double(pw) / height);
  const double dist = radius / std::sin(std::atan(half)) * 1.02;
  c.orthographic = false;
  c.eye = add(centre, mul(from, dist));
  set_axes(c, mul(from, -1.0), up);
  c.focal = 0.5 * height / std::tan(0.5 * fov);
  c.cx = pw * 0.5, c.cy = height * 0.5;
  return c;
}

Camera scene_camera(bool orthographic, const std::array<double, 3>& position, const std::array<double, 3>& target,
                    const std::array<double, 3>& up, double fov_degrees, double view_height, int pw, int height) {
  Camera c;
  c.orthographic = orthographic;
  c.eye = position;
  set_axes(c, sub(target, position), up);
  c.cx = pw * 0.5, c.cy = height * 0.5;
  if (orthographic) c.scale = height / view_height;
  else c.focal = 0.5 * height / std::tan(0.5 * fov_degrees * std::numbers::pi / 180.0);
  return c;
}

Rgb colormap(double u) {
  if (!std::isfinite(u)) u = 0.0;
  u = std::clamp(u, 0.0, 1.0);
  const double level = std::round(u * 255.0) / 255.0 * 8.0;
  const int k = std::min(7, int(level));
  const double t = level - k;
  Rgb c;
  for (int i = 0; i < 3; ++i) c[size_t(i)] = uint8_t(std::lround(stops[k][i] + t * (stops[k + 1][i] - stops[k][i])));
  return c;
}

std::optional<std::vector<double>> colour_values(const Frame& f, const std::string& quantity) {
  std::vector<double> out(size_t(f.count), 0.0);
  if (quantity == "velocity") {
    const FrameArray* v = f.find("velocity");
    if (!v || v->components != 3) return std::nullopt;
    for (int64_t i = 0; i < f.count; ++i) {
      const double* p = &v->values[size_t(i) * 3];
      out[size_t(i)] = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    }
    return out;
  }
  const std::string name = quantity.rfind("weight:", 0) == 0 ? "weight." + quantity.substr(7) : quantity;
  const FrameArray* a = f.find(name);
  if (!a || a->components != 1) return std::nullopt;
  return a->values;
}

Image splat(const Frame& f, const std::vector<double>& values, const Camera& cam, const SplatOptions& o) {
  Image img(o.width, o.height, background);
  const int pw = plot_width(o.width);
  std::vector<float> depth(size_t(pw) * size_t(o.height), std::numeric_limits<float>::infinity());
  const FrameArray* set = f.find("set_index");
  const double radius = o.spacing * o.radius;
  const V3 to_light = unit({-0.4, 0.6, 1.0});  // camera axes (right, up, towards the viewer): upper left, in front
  for (int64_t i = 0; i < f.count; ++i) {
    const int s = set ? int(set->values[size_t(i)]) : 0;
    const bool is_boundary = s >= 0 && size_t(s) < o.set_is_boundary.size() && o.set_is_boundary[size_t(s)];
    if (is_boundary && !o.show_boundary) continue;
    if (s >= 0 && size_t(s) < o.set_hidden.size() && o.set_hidden[size_t(s)]) continue;
    const V3 p = {f.position[size_t(i) * 3], f.position[size_t(i) * 3 + 1], f.position[size_t(i) * 3 + 2]};
    if (is_boundary && o.cutaway && !faces_away(p, o.walls, cam)) continue;
    const V3 q = cam.project(p);
    if (!cam.orthographic && q[2] <= 0) continue;
    const double rp = radius * cam.pixels_per_metre(q[2]);
    // A particle off at infinity (or NaN, after a blow-up) is not drawn rather than overflowing the pixel loop.
    if (!(std::abs(q[0]) < 1e7 && std::abs(q[1]) < 1e7 && rp > 0.0 && rp < 1e4)) continue;
    // 2D: boundaries lie under everything else; 3D: true depth.
    const double z0 = o.dimensions == 2 ? (is_boundary ? 1.0 : 0.0) : q[2];
    const Rgb base = is_boundary ? boundary_grey : colormap((values[size_t(i)] - o.lo) / (o.hi > o.lo ? o.hi - o.lo : 1.0));
    const int x0 = int(std::floor(q[0] - rp)), x1 = int(std::ceil(q[0] + rp)), y0 = int(std::floor(q[1] - rp)),
              y1 = int(std::ceil(q[1] + rp));
    for (int y = std::max(y0, 0); y <= std::min(y1, o.height - 1); ++y)
      for (int x = std::max(x0, 0); x <= std::min(x1, pw - 1); ++x) {
        const double dx = (x + 0.5 - q[0]) / rp, dy = (y + 0.5 - q[1]) / rp, r2 = dx * dx + dy * dy;
        if (r2 > 1.0) continue;
        const double nz = std::sqrt(1.0 - r2);
        const double z = o.dimensions == 2 ? z0 : z0 - nz * radius;
        float& zb = depth[size_t(y) * size_t(pw) + size_t(x)];
        if (!(z < zb)) continue;
        zb = float(z);
        Rgb c = base;
        if (o.dimensions == 3) {
          // Lambert with an ambient floor; the sphere's normal is (dx, -dy, nz) in camera axes.
          const double shade = 0.45 + 0.55 * std::max(0.0, dx * to_light[0] - dy * to_light[1] + nz * to_light[2]);
          for (auto& ch : c) ch = uint8_t(std::lround(std::min(255.0, ch * shade)));
        }
        img.set(x, y, c);
      }
  }
  // The colour bar, its range and title, and the time.
  const int scale = o.height >= 400 ? 2 : 1;
  const int bx0 = pw + 20, bx1 = pw + 20 + 14 * scale, by0 = 30 * scale, by1 = o.height - 30 * scale;
  for (int y = by0; y < by1; ++y) img.fill_rect(bx0, y, bx1, y + 1, colormap(1.0 - double(y - by0) / std::max(1, by1 - by0 - 1)));
  char lo[32], hi[32], t[48];
  std::snprintf(hi, sizeof hi, "%.3g", o.hi);
  std::snprintf(lo, sizeof lo, "%.3g", o.lo);
  std::snprintf(t, sizeof t, "t = %.3f s", o.time);
  img.draw_text(bx0, by0 - 10 * scale, hi, text_colour, scale);
  img.draw_text(bx0, by1 + 3 * scale, lo, text_colour, scale);
  img.draw_text(8 * scale, 8 * scale, t, text_colour, scale);
  img.draw_text(8 * scale, 8 * scale + 10 * scale, o.quantity_label, text_colour, scale);
  return img;
}

}  // namespace usph::render
