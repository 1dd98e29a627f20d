// A triangle mesh as meshing produces it, with the measures and the OBJ text the outputs and tests need.
// Plain data; no OpenVDB here, so readers of meshes do not pay for its headers.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace usph::mesh {

struct TriangleMesh {
  std::vector<std::array<double, 3>> vertices;   // m
  std::vector<std::array<uint32_t, 3>> triangles;  // counter-clockwise seen from outside (outward normals)

  // Enclosed volume (m^3, divergence theorem; meaningful for a closed mesh) and surface area (m^2).
  double volume() const;
  double area() const;
  // Edges used by other than exactly two triangles: 0 for a closed (watertight, edge-manifold) mesh.
  int64_t open_edges() const;
  // Wavefront OBJ: `# comment` lines, then v and f records (1-based indices).
  std::string to_obj(const std::string& comment) const;
};

}  // namespace usph::mesh
