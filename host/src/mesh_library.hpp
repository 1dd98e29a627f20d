// Loads the surface-mesh module (host/mesh/mesh_module.hpp) on first use: <prefix>/<libdir>/usph/libusph_mesh.so
// beside the usph binary's ../ (the build tree mirrors the install).
#pragma once

#include "mesh_module.hpp"

namespace usph::host {

// The module's surface entry, loaded once (thread-safe). Throws std::runtime_error naming the file, why it did
// not load and what to do.
mesh::SurfaceFunction mesh_surface_function();

}  // namespace usph::host
