// The particle surface mesher (host/mesh): a ball and a box of lattice particles come back as closed meshes with
// the volume and area of the shapes they sample; bad options are refused with the words a scene error quotes.
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

#include "particle_surface.hpp"

namespace {

using usph::mesh::ParticleSurface;
using usph::mesh::SurfaceOptions;
using Points = std::vector<std::array<double, 3>>;

// Cell-centred lattice points of spacing d inside a ball of radius R about the origin.
Points ball(double d, double R) {
  Points p;
  const int n = int(std::ceil(R / d));
  for (int i = -n; i < n; ++i)
    for (int j = -n; j < n; ++j)
      for (int k = -n; k < n; ++k) {
        const double x = (i + 0.5) * d, y = (j + 0.5) * d, z = (k + 0.5) * d;
        if (x * x + y * y + z * z <= R * R) p.push_back({x, y, z});
      }
  return p;
}

SurfaceOptions defaults(double d) {
  SurfaceOptions o;
  o.spacing = d;
  return o;
}

TEST(ParticleSurface, BallOfTwentySpacingsHasTheSpheresVolumeWithinThreePercentAndAreaWithinFive) {
  const double d = 0.01, R = 0.2;
  const ParticleSurface s(ball(d, R), defaults(d));
  const double volume = 4.0 / 3.0 * std::numbers::pi * R * R * R, area = 4.0 * std::numbers::pi * R * R;
  EXPECT_EQ(s.mesh().open_edges(), 0);
  EXPECT_NEAR(s.mesh().volume() / volume, 1.0, 0.03);
  EXPECT_NEAR(s.mesh().area() / area, 1.0, 0.05);
  std::printf("ball R = 20 d: volume %+.2f %%, area %+.2f %%, %zu triangles\n", 100 * (s.mesh().volume() / volume - 1),
              100 * (s.mesh().area() / area - 1), s.mesh().triangles.size());
}

// Without smoothing the volume holds but the lattice shows through as bumps: the area is about 9 % high.
TEST(ParticleSurface, UnsmoothedBallKeepsItsVolumeWithBumpsOnItsSurface) {
  const double d = 0.01, R = 0.2;
  SurfaceOptions o = defaults(d);
  o.smoothing = 0;
  const ParticleSurface s(ball(d, R), o);
  const double volume = 4.0 / 3.0 * std::numbers::pi * R * R * R, area = 4.0 * std::numbers::pi * R * R;
  EXPECT_EQ(s.mesh().open_edges(), 0);
  EXPECT_NEAR(s.mesh().volume() / volume, 1.0, 0.03);
  EXPECT_GT(s.mesh().area() / area, 1.0);
  EXPECT_LT(s.mesh().area() / area, 1.12);
}

TEST(ParticleSurface, BoxOfParticlesHasItsFacesHalfASpacingOutsideItsOuterCentres) {
  // 16 x 8 x 12 particles fill a 0.16 x 0.08 x 0.12 m box: the surface lies on the box's faces (edges rounded).
  const double d = 0.01;
  Points p;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 12; ++k) p.push_back({(i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d});
  const ParticleSurface s(p, defaults(d));
  EXPECT_EQ(s.mesh().open_edges(), 0);
  // Smoothing rounds the twelve edges: a box this thin (8 d) loses about 9 % of its volume there.
  const double volume_ratio = s.mesh().volume() / (0.16 * 0.08 * 0.12);
  EXPECT_GT(volume_ratio, 0.85);
  EXPECT_LT(volume_ratio, 1.0);
  double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
  for (const auto& v : s.mesh().vertices)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[size_t(a)]), hi[a] = std::max(hi[a], v[size_t(a)]);
  const double size[3] = {0.16, 0.08, 0.12};
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(lo[a], 0.0, 0.25 * d) << "axis " << a;
    EXPECT_NEAR(hi[a], size[a], 0.25 * d) << "axis " << a;
  }
}

TEST(ParticleSurface, TwoBallsFarApartGiveTwoClosedShellsAndNoParticlesGiveNoTriangles) {
  const double d = 0.01;
  Points p = ball(d, 0.05);
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i) p.push_back({p[i][0] + 0.5, p[i][1], p[i][2]});
  const ParticleSurface two(p, defaults(d));
  const ParticleSurface one(ball(d, 0.05), defaults(d));
  EXPECT_EQ(two.mesh().open_edges(), 0);
  EXPECT_NEAR(two.mesh().volume(), 2.0 * one.mesh().volume(), 1e-2 * one.mesh().volume());
  const ParticleSurface none({}, defaults(d));
  EXPECT_TRUE(none.mesh().triangles.empty());
  EXPECT_EQ(none.mesh().volume(), 0.0);
}

TEST(ParticleSurface, OptionsOutOfRangeAreNamed) {
  SurfaceOptions o = defaults(0.01);
  EXPECT_EQ(usph::mesh::check_options(o), "");
  o.radius = 0.4;
  EXPECT_EQ(usph::mesh::check_options(o), "radius must be in [0.5, 4] particle spacings");
  o.radius = 1.0;
  o.voxel = 0.7;
  EXPECT_EQ(usph::mesh::check_options(o),
            "voxel must be in (0, radius / 1.5] particle spacings (a sphere under 1.5 voxels is not rasterised)");
  o.voxel = 0.5;
  o.smoothing = 11;
  EXPECT_EQ(usph::mesh::check_options(o), "smoothing must be 0 to 10 iterations");
  EXPECT_THROW(ParticleSurface({{0.0, 0.0, 0.0}}, o), std::invalid_argument);
}

}  // namespace
