// The surface-mesh module (libusph_mesh.so): particle_surface.cpp and OpenVDB behind one entry, which the host loads
// on the first mesh a run writes (host/src/mesh_library.cpp), so that a run without meshes never maps OpenVDB (about
// 27 MB of resident pages, mapped at start while it was linked into usph). Internal to usph: built with the host by
// the same compiler and standard library, so C++ types and exceptions cross it; it is not the plugin ABI.
#pragma once

#include <array>
#include <filesystem>
#include <vector>

#include "particle_surface.hpp"

namespace usph::mesh {

struct SurfaceRequest {
  const std::vector<std::array<double, 3>>* centres = nullptr;
  SurfaceOptions options;
  TriangleMesh* mesh = nullptr;                // receives the triangle mesh (when set)
  const std::filesystem::path* vdb = nullptr;  // the level set is written there (when set)
};

// Builds the surface of request.centres (ParticleSurface's preconditions and exceptions).
using SurfaceFunction = void (*)(const SurfaceRequest& request);
// The entry's symbol; the suffix is bumped whenever SurfaceRequest changes.
inline constexpr const char* surface_symbol = "usph_mesh_surface_v1";

}  // namespace usph::mesh
