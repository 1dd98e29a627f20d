#include "mesh_module.hpp"

extern "C" __attribute__((visibility("default"))) void usph_mesh_surface_v1(const usph::mesh::SurfaceRequest& r) {
  const usph::mesh::ParticleSurface surface(*r.centres, r.options);
  if (r.mesh) *r.mesh = surface.mesh();
  if (r.vdb) surface.write_vdb(*r.vdb);
}
