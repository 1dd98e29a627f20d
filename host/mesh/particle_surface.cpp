#include "particle_surface.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <tuple>
#include <stdexcept>
#include <string>

#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetFilter.h>
#include <openvdb/tools/FastSweeping.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>

namespace usph::mesh {

namespace {

// The particle list interface ParticlesToLevelSet reads: positions in index-independent world units, one radius.
struct SphereList {
  using PosType = openvdb::Vec3R;
  const std::vector<std::array<double, 3>>& centres;
  double radius;
  size_t size() const { return centres.size(); }
  void getPos(size_t n, openvdb::Vec3R& p) const { p = openvdb::Vec3R(centres[n][0], centres[n][1], centres[n][2]); }
  void getPosRad(size_t n, openvdb::Vec3R& p, openvdb::Real& r) const {
    getPos(n, p);
    r = radius;
  }
};

void initialize_once() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

}  // namespace

struct ParticleSurface::Grid {
  openvdb::FloatGrid::Ptr grid;
};

std::string check_options(const SurfaceOptions& o) {
  if (!(o.spacing > 0.0)) return "the particle spacing must be positive";
  if (!(o.radius >= 0.5 && o.radius <= 4.0)) return "radius must be in [0.5, 4] particle spacings";
  if (!(o.voxel > 0.0 && o.voxel <= o.radius / 1.5))
    return "voxel must be in (0, radius / 1.5] particle spacings (a sphere under 1.5 voxels is not rasterised)";
  if (o.smoothing < 0 || o.smoothing > 10) return "smoothing must be 0 to 10 iterations";
  return "";
}

namespace {

struct Built {
  openvdb::FloatGrid::Ptr grid;
  TriangleMesh mesh;
};

// The pipeline with the inward offset `erode` (m) given.
Built build(const std::vector<std::array<double, 3>>& centres, const SurfaceOptions& o, double erode) {
  const double voxel = o.voxel * o.spacing, r = o.radius * o.spacing;
  // The band: OpenVDB's three voxels, and two more inside the offset surface than its inward shift.
  const double half_width = (std::max(3.0, 2.0 + std::ceil(erode / voxel))) * voxel;
  Built b;
  b.grid = openvdb::FloatGrid::create(float(half_width));
  b.grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel));
  b.grid->setGridClass(openvdb::GRID_LEVEL_SET);
  b.grid->setName("surface");
  if (centres.empty()) return b;
  {
    openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*b.grid);
    raster.rasterizeSpheres(SphereList{centres, r});
    raster.finalize(true);
  }
  // Inside a union of spheres the values are distances to the nearest sphere, not to the surface (near zero
  // between centres): re-distanced from the zero crossing (fast sweeping) before the offset reads them.
  b.grid = openvdb::tools::sdfToSdf(*b.grid, 0.0f, 1);
  b.grid->setName("surface");
  if (o.smoothing > 0) {
    openvdb::tools::LevelSetFilter<openvdb::FloatGrid> filter(*b.grid);
    for (int i = 0; i < o.smoothing; ++i) filter.gaussian(1);
  }
  const float shift = float(erode);
  for (auto it = b.grid->tree().beginValueOn(); it; ++it) it.setValue(*it + shift);
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*b.grid, points, triangles, quads, 0.0, 0.0);
  b.mesh.vertices.reserve(points.size());
  for (const auto& p : points) b.mesh.vertices.push_back({double(p[0]), double(p[1]), double(p[2])});
  b.mesh.triangles.reserve(triangles.size() + 2 * quads.size());
  // volumeToMesh winds polygons clockwise seen from outside; reversed here for outward normals.
  for (const auto& t : triangles) b.mesh.triangles.push_back({t[0], t[2], t[1]});
  for (const auto& q : quads) {
    b.mesh.triangles.push_back({q[0], q[2], q[1]});
    b.mesh.triangles.push_back({q[0], q[3], q[2]});
  }
  return b;
}

// The inward offset, in spacings, that gives a lattice ball of radius 8 d (2,109 particles) its particles' own
// volume N d^3: found by secant steps on the ball's mesh volume, once per (radius, voxel, smoothing). A ball
// samples the lattice in every orientation, as a free surface does.
double closing_offset(const SurfaceOptions& o) {
  static std::mutex mutex;
  static std::map<std::tuple<double, double, int>, double> cache;
  const auto key = std::make_tuple(o.radius, o.voxel, o.smoothing);
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
  }
  constexpr int n = 8;
  std::vector<std::array<double, 3>> ball;
  for (int i = -n; i < n; ++i)
    for (int j = -n; j < n; ++j)
      for (int k = -n; k < n; ++k) {
        const double x = i + 0.5, y = j + 0.5, z = k + 0.5;
        if (x * x + y * y + z * z <= n * n) ball.push_back({x, y, z});
      }
  SurfaceOptions unit = o;
  unit.spacing = 1.0;
  auto excess = [&](double e) { return build(ball, unit, e).mesh.volume() / double(ball.size()) - 1.0; };
  // Bracketing guesses: the sphere radius less half a spacing, and the depth of a lattice face's valleys.
  double e0 = o.radius - 0.5, e1 = 0.5 * e0, f0 = excess(e0), f1 = excess(e1);
  for (int it = 0; it < 4 && std::abs(f1) > 1e-4 && f1 != f0; ++it) {
    const double e2 = std::clamp(e1 - f1 * (e1 - e0) / (f1 - f0), 0.0, o.radius);
    e0 = e1, f0 = f1, e1 = e2, f1 = excess(e2);
  }
  std::lock_guard<std::mutex> lock(mutex);
  cache[key] = e1;
  return e1;
}

}  // namespace

double closing_offset_in_spacings(const SurfaceOptions& o) { return closing_offset(o); }

ParticleSurface::ParticleSurface(const std::vector<std::array<double, 3>>& centres, const SurfaceOptions& o)
    : grid_(std::make_unique<Grid>()) {
  if (const std::string problem = check_options(o); !problem.empty()) throw std::invalid_argument("ParticleSurface: " + problem);
  initialize_once();
  Built b = build(centres, o, closing_offset(o) * o.spacing);
  grid_->grid = b.grid;
  mesh_ = std::move(b.mesh);
}

ParticleSurface::~ParticleSurface() = default;

void ParticleSurface::write_vdb(const std::filesystem::path& file) const {
  const std::filesystem::path tmp =
      file.parent_path() / ("." + file.filename().string() + ".tmp" + std::to_string(::getpid()));
  try {
    openvdb::io::File out(tmp.string());
    out.write({grid_->grid});
    out.close();
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write " + file.string() + ": " + e.what());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + file.string() + ": " + ec.message());
  }
}

}  // namespace usph::mesh
