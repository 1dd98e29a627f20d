// glTF skinned animation (host/src/gltf_animation.cpp): the two-joint bar fixture (fixtures/make_bar_gltf.py) posed
// against hand-computed rotations, looping, binding points to the skin, the winding number and distance queries,
// the shipped fox's cycle lengths, and the errors for a missing file, a file that is not glTF and an unknown
// animation.
#include <cmath>

#include <gtest/gtest.h>

#include "gltf_animation.hpp"

using usph::host::GltfError;
using usph::host::Point3;
using usph::host::SkinnedMesh;

namespace {

const std::string kBar = std::string(USPH_SOURCE_DIR) + "/tests/unit/fixtures/bar.gltf";
const std::string kFox = std::string(USPH_SOURCE_DIR) + "/../shared/assets/fox/Fox.gltf";

// Where the bar's vertex (x, y, z) of the x = 2 end is when j1 has turned by angle a about z through (1, 0, 0).
Point3 turned(const Point3& p, double a) {
  const double rx = p[0] - 1.0, ry = p[1];
  return {1.0 + std::cos(a) * rx - std::sin(a) * ry, std::sin(a) * rx + std::cos(a) * ry, p[2]};
}

// Every corner of the posed triangles that sits at x0 in the bind pose (the same vertex order each time).
std::vector<std::pair<Point3, Point3>> corners(const SkinnedMesh& m, double t) {
  const auto bind = SkinnedMesh(kBar, "Still").pose(0.0), now = m.pose(t);
  std::vector<std::pair<Point3, Point3>> out;
  for (size_t f = 0; f < bind.size(); ++f)
    for (size_t c = 0; c < 3; ++c) out.emplace_back(bind[f][c], now[f][c]);
  return out;
}

std::string error_of(const std::string& file, const std::string& animation) {
  try {
    SkinnedMesh m(file, animation);
  } catch (const GltfError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(GltfAnimation, BarBendsAboutItsSecondJointBySlerp) {
  const SkinnedMesh bar(kBar, "Bend");
  EXPECT_DOUBLE_EQ(bar.duration(), 1.0);
  EXPECT_EQ(bar.triangle_count(), 20u);
  // At t = 0.5 s the slerp of 0 and 90 degrees is 45: the far end turns rigidly, the middle ring by half the
  // blended matrix (linear blend skinning), the near end not at all.
  const double a = M_PI / 4;
  for (const auto& [x0, x] : corners(bar, 0.5)) {
    Point3 want = x0;
    if (x0[0] == 2.0) want = turned(x0, a);
    if (x0[0] == 1.0) {
      const Point3 r = turned(x0, a);
      for (size_t k = 0; k < 3; ++k) want[k] = 0.5 * (x0[k] + r[k]);
    }
    for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(x[k], want[k], 1e-6) << "vertex at x0 = " << x0[0] << ", axis " << k;
  }
}

TEST(GltfAnimation, CycleLoops) {
  const SkinnedMesh bar(kBar, "Bend");
  const auto once = bar.pose(0.3), again = bar.pose(2.3);
  for (size_t f = 0; f < once.size(); ++f)
    for (size_t c = 0; c < 3; ++c)
      for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(again[f][c][k], once[f][c][k], 1e-9);
}

TEST(GltfAnimation, PointsBoundInTheRestPoseTakeTheWeightsOfTheirNearestSkin) {
  const SkinnedMesh bar(kBar, "Bend");
  // By the far end cap (j1 only), by the near one (j0 only), and under the side face at the middle ring (half each).
  const std::vector<Point3> pts{{1.95, 0.3, 0.3}, {0.05, 0.1, 0.0}, {1.0, 0.45, 0.0}};
  const auto binding = bar.bind_rest(pts);
  std::vector<Point3> out;
  bar.move(binding, 0.0, out);  // the animation starts at the bind pose
  for (size_t i = 0; i < pts.size(); ++i)
    for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(out[i][k], pts[i][k], 1e-9) << "point " << i;
  bar.move(binding, 0.5, out);
  const Point3 far = turned(pts[0], M_PI / 4), mid = turned(pts[2], M_PI / 4);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(out[0][k], far[k], 1e-6);
    EXPECT_NEAR(out[1][k], pts[1][k], 1e-9);
    EXPECT_NEAR(out[2][k], 0.5 * (pts[2][k] + mid[k]), 1e-6);
  }
}

TEST(GltfAnimation, WindingNumberAndDistanceOfTheBar) {
  const auto tris = SkinnedMesh(kBar, "Still").pose(0.0);
  EXPECT_NEAR(usph::host::winding_number(tris, {1.0, 0.1, -0.2}), 1.0, 1e-12);
  EXPECT_NEAR(usph::host::winding_number(tris, {0.01, 0.49, 0.49}), 1.0, 1e-12);
  EXPECT_NEAR(usph::host::winding_number(tris, {2.2, 0.0, 0.0}), 0.0, 1e-12);
  EXPECT_NEAR(usph::host::winding_number(tris, {1.0, 3.0, 0.0}), 0.0, 1e-12);
  EXPECT_NEAR(usph::host::distance_to_triangles(tris, {1.0, 0.0, 0.0}), 0.5, 1e-12);  // to a side face
  EXPECT_NEAR(usph::host::distance_to_triangles(tris, {3.0, 0.0, 0.0}), 1.0, 1e-12);  // to the end cap
  EXPECT_NEAR(usph::host::distance_to_triangles(tris, {3.0, 1.5, 0.5}), std::sqrt(2.0), 1e-12);  // to an edge
}

TEST(GltfAnimation, FoxCyclesHaveTheLengthsOfTheFile) {
  // The file's animation input accessors end at 3.4166667, 0.7083333 and 1.1583333 s.
  EXPECT_NEAR(SkinnedMesh(kFox, "Survey").duration(), 3.4166667, 1e-6);
  EXPECT_NEAR(SkinnedMesh(kFox, "Walk").duration(), 0.7083333, 1e-6);
  const SkinnedMesh run(kFox, "Run");
  EXPECT_NEAR(run.duration(), 1.1583333, 1e-6);
  EXPECT_EQ(run.triangle_count(), 576u);
  // The skinned fox is closed: a point in its chest is inside, one beside it outside.
  const auto tris = run.pose(0.0);
  EXPECT_NEAR(usph::host::winding_number(tris, {0.0, 40.0, 30.0}), 1.0, 1e-9);
  EXPECT_NEAR(usph::host::winding_number(tris, {40.0, 40.0, 30.0}), 0.0, 1e-9);
}

TEST(GltfAnimation, ErrorsNameTheFileAndWhatIsWrong) {
  EXPECT_EQ(error_of("/nonexistent/fox.gltf", "Run"),
            "mesh file '/nonexistent/fox.gltf' does not exist (a path relative to the scene file)");
  EXPECT_EQ(error_of(std::string(USPH_SOURCE_DIR) + "/README.md", "Run"),
            "mesh file '" + std::string(USPH_SOURCE_DIR) + "/README.md' is not a glTF 2.0 file (expected a .gltf or .glb file)");
  const std::string broken = std::string(USPH_SOURCE_DIR) + "/tests/unit/fixtures/broken.gltf";
  EXPECT_EQ(error_of(broken, "Run").rfind("mesh file '" + broken + "' could not be read as glTF 2.0 (assimp: ", 0), 0u)
      << error_of(broken, "Run");
  EXPECT_EQ(error_of(kFox, "Gallop"),
            "mesh file '" + kFox + "' has no animation 'Gallop' (its animations: 'Survey', 'Walk', 'Run')");
}
