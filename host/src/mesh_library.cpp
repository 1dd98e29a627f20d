// Compiled only with surface meshes (USPH_MESH): without them the module and its header do not exist.
#ifdef USPH_HAVE_MESH

#include "mesh_library.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include <boost/dll/runtime_symbol_info.hpp>

namespace usph::host {

namespace {

mesh::SurfaceFunction load() {
  std::error_code ec;
  const std::filesystem::path exe = boost::dll::program_location(ec);
  const std::filesystem::path file = exe.parent_path().parent_path() / USPH_MESH_MODULE_SUBDIR / "libusph_mesh.so";
  const std::string fix = "; it is built and installed with usph when OpenVDB is found (apt-get install "
                          "libopenvdb-dev, then rebuild), or leave output.mesh out of the scene";
  if (ec) throw std::runtime_error("surface meshes: cannot locate the usph executable (" + ec.message() + ")" + fix);
  // RTLD_LOCAL: OpenVDB's symbols stay out of the plugins' way; never closed (it runs to the end of the process).
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw std::runtime_error("surface meshes: cannot load " + file.string() + ": " + dlerror() + fix);
  void* entry = dlsym(handle, mesh::surface_symbol);
  if (!entry)
    throw std::runtime_error("surface meshes: " + file.string() + " has no " + mesh::surface_symbol +
                             " (a module from another build of usph)" + fix);
  return reinterpret_cast<mesh::SurfaceFunction>(entry);
}

}  // namespace

mesh::SurfaceFunction mesh_surface_function() {
  static const mesh::SurfaceFunction f = load();
  return f;
}

}  // namespace usph::host

#endif
