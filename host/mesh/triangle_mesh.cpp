#include "triangle_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <unordered_map>

namespace usph::mesh {

namespace {

using V3 = std::array<double, 3>;

V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace

double TriangleMesh::volume() const {
  // Signed tetrahedra from the origin; relative to the first vertex to keep round-off small far from the origin.
  if (vertices.empty()) return 0.0;
  const V3 o = vertices[0];
  double six_v = 0.0;
  for (const auto& t : triangles) {
    const V3 a = sub(vertices[t[0]], o), b = sub(vertices[t[1]], o), c = sub(vertices[t[2]], o);
    six_v += dot(a, cross(b, c));
  }
  return six_v / 6.0;
}

double TriangleMesh::area() const {
  double twice = 0.0;
  for (const auto& t : triangles) {
    const V3 n = cross(sub(vertices[t[1]], vertices[t[0]]), sub(vertices[t[2]], vertices[t[0]]));
    twice += std::sqrt(dot(n, n));
  }
  return 0.5 * twice;
}

int64_t TriangleMesh::open_edges() const {
  std::unordered_map<uint64_t, int> uses;
  uses.reserve(triangles.size() * 2);
  for (const auto& t : triangles)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = t[size_t(e)], b = t[size_t((e + 1) % 3)];
      ++uses[(uint64_t(std::min(a, b)) << 32) | std::max(a, b)];
    }
  return std::count_if(uses.begin(), uses.end(), [](const auto& kv) { return kv.second != 2; });
}

std::string TriangleMesh::to_obj(const std::string& comment) const {
  std::string out;
  out.reserve(vertices.size() * 40 + triangles.size() * 24 + comment.size() + 64);
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out += "# " + line + "\n";
  char buf[96];
  for (const auto& v : vertices) {
    std::snprintf(buf, sizeof buf, "v %.7g %.7g %.7g\n", v[0], v[1], v[2]);
    out += buf;
  }
  for (const auto& t : triangles) {
    std::snprintf(buf, sizeof buf, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
    out += buf;
  }
  return out;
}

}  // namespace usph::mesh
