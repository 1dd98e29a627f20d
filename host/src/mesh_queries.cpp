// Point queries against a triangle mesh: inside (generalized winding number) and distance, for sampling particles
// inside a posed character and measuring how closely a fluid follows its skin (gltf_animation.hpp).
#include <algorithm>
#include <cmath>

#include "gltf_animation.hpp"

namespace usph::host {

namespace {
Point3 sub(const Point3& a, const Point3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Point3& a, const Point3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double len(const Point3& a) { return std::sqrt(dot(a, a)); }
Point3 cross(const Point3& a, const Point3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
}  // namespace

double winding_number(const std::vector<std::array<Point3, 3>>& triangles, const Point3& p) {
  // Each triangle's signed solid angle (Van Oosterom & Strackee 1983), summed over the sphere's 4 pi.
  double omega = 0.0;
  for (const auto& t : triangles) {
    const Point3 a = sub(t[0], p), b = sub(t[1], p), c = sub(t[2], p);
    const double la = len(a), lb = len(b), lc = len(c);
    const double num = dot(a, cross(b, c));
    const double den = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
    omega += 2.0 * std::atan2(num, den);
  }
  return omega / (4.0 * M_PI);
}

namespace {
// The barycentric coordinates (of a, b, c) of the point of triangle abc closest to p (Ericson, Real-Time Collision
// Detection, 5.1.5).
std::array<double, 3> closest_barycentric(const Point3& p, const Point3& a, const Point3& b, const Point3& c) {
  const Point3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {1.0, 0.0, 0.0};
  const Point3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return {0.0, 1.0, 0.0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return {1.0 - v, v, 0.0};
  }
  const Point3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return {0.0, 0.0, 1.0};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {1.0 - w, 0.0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0.0, 1.0 - w, w};
  }
  const double denom = 1.0 / (va + vb + vc), v = vb * denom, w = vc * denom;
  return {1.0 - v - w, v, w};
}

double distance_at(const Point3& p, const std::array<Point3, 3>& t, const std::array<double, 3>& l) {
  Point3 q;
  for (size_t k = 0; k < 3; ++k) q[k] = l[0] * t[0][k] + l[1] * t[1][k] + l[2] * t[2][k];
  return len(sub(p, q));
}
}  // namespace

double distance_to_triangles(const std::vector<std::array<Point3, 3>>& triangles, const Point3& p) {
  double best = INFINITY;
  for (const auto& t : triangles) best = std::min(best, distance_at(p, t, closest_barycentric(p, t[0], t[1], t[2])));
  return best;
}

size_t closest_triangle(const std::vector<std::array<Point3, 3>>& triangles, const Point3& p, std::array<double, 3>& bary,
                        bool facing_inwards) {
  double best = INFINITY;
  size_t at = triangles.size();
  for (size_t f = 0; f < triangles.size(); ++f) {
    const auto& t = triangles[f];
    const auto l = closest_barycentric(p, t[0], t[1], t[2]);
    if (facing_inwards) {
      // p must lie behind the face (against its outward, counterclockwise normal).
      Point3 q;
      for (size_t k = 0; k < 3; ++k) q[k] = l[0] * t[0][k] + l[1] * t[1][k] + l[2] * t[2][k];
      if (dot(sub(p, q), cross(sub(t[1], t[0]), sub(t[2], t[0]))) > 0.0) continue;
    }
    if (const double dist = distance_at(p, t, l); dist < best) best = dist, at = f, bary = l;
  }
  if (at == triangles.size() && facing_inwards) return closest_triangle(triangles, p, bary, false);
  return at;
}

}  // namespace usph::host
