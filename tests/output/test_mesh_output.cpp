// `output: {mesh: ...}`: a ball of particles run by `usph run` leaves mesh_ball_NNNNN.obj and .vdb per frame; VTK's
// OBJ reader reads the mesh back closed, with the sphere's volume within 3 % and its area within 5 %.
#include <stdlib.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "../common/command.hpp"
#include "../common/temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path test_dir = fs::path(USPH_SOURCE_DIR) / "tests" / "output";

struct TempDir : test_support::TempDir {
  TempDir() : test_support::TempDir("usph-mesh-test") {}
};

TEST(MeshOutput, BallMeshReadByVtkIsClosedWithTheSpheresVolumeAndArea) {
  TempDir out;
  ASSERT_FALSE(out.path().empty());
  const auto run = test_support::run_command(std::string(USPH_EXE) + " run '" + (test_dir / "mesh_sphere_3d.yaml").string() +
                                             "' --quiet --out '" + out.path().string() + "'");
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("usph: meshes: "), std::string::npos) << run.output;
  // Frames 0 and 1 (end 0.001 s at 1000 fps), both formats, and no temporary left beside them.
  for (const char* name : {"mesh_ball_00000.obj", "mesh_ball_00001.obj", "mesh_ball_00000.vdb", "mesh_ball_00001.vdb"})
    EXPECT_TRUE(fs::exists(out.path() / name)) << name;
  for (const auto& e : fs::directory_iterator(out.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  // OpenVDB files open with the int32 magic 0x56444220.
  std::ifstream vdb(out.path() / "mesh_ball_00001.vdb", std::ios::binary);
  int32_t magic = 0;
  vdb.read(reinterpret_cast<char*>(&magic), sizeof magic);
  EXPECT_EQ(magic, 0x56444220);

  const auto read = test_support::run_command("/usr/bin/python3 '" + (test_dir / "read_obj.py").string() + "' '" +
                                              (out.path() / "mesh_ball_00001.obj").string() + "'");
  ASSERT_EQ(read.status, 0) << read.output;
  std::istringstream fields(read.output);
  long points = 0, triangles = 0, open_edges = -1;
  double volume = 0.0, area = 0.0;
  fields >> points >> triangles >> volume >> area >> open_edges;
  ASSERT_TRUE(fields) << read.output;
  const double R = 0.2;
  EXPECT_GT(triangles, 10000);
  EXPECT_EQ(open_edges, 0);
  EXPECT_NEAR(volume / (4.0 / 3.0 * std::numbers::pi * R * R * R), 1.0, 0.03);
  EXPECT_NEAR(area / (4.0 * std::numbers::pi * R * R), 1.0, 0.05);
}

// `behaviors: [gravity]` selects the particles whose blended gravity weight is at least 0.5: the whole ball here,
// so its mesh is the set's mesh, vertex for vertex.
TEST(MeshOutput, BehaviorSelectionMeshesTheParticlesCarryingIt) {
  TempDir out;
  ASSERT_FALSE(out.path().empty());
  std::ifstream in(test_dir / "mesh_sphere_3d.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "mesh: {sets: [ball], format: [obj, vdb]}";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "mesh: {sets: [ball], behaviors: [gravity], format: obj}");
  std::ofstream(out.path() / "scene.yaml") << text;
  const auto run = test_support::run_command(std::string(USPH_EXE) + " run '" + (out.path() / "scene.yaml").string() +
                                             "' --quiet --out '" + (out.path() / "run").string() + "'");
  ASSERT_EQ(run.status, 0) << run.output;
  std::ifstream a(out.path() / "run" / "mesh_ball_00000.obj"), b(out.path() / "run" / "mesh_gravity_00000.obj");
  std::string sa((std::istreambuf_iterator<char>(a)), {}), sb((std::istreambuf_iterator<char>(b)), {});
  ASSERT_FALSE(sa.empty());
  // Everything after the first (comment) line is the same mesh.
  EXPECT_EQ(sa.substr(sa.find('\n')), sb.substr(sb.find('\n')));
  EXPECT_FALSE(fs::exists(out.path() / "run" / "mesh_ball_00000.vdb"));
}

// The host loads OpenVDB's module (lib/usph/libusph_mesh.so beside its bin/) only for meshes. A usph binary without
// it beside: the run stops before its first step, exit code 1, naming the file, why and what to do, and writes no
// frame; `usph check` says the same.
TEST(MeshOutput, AMissingMeshModuleStopsTheRunBeforeItsFirstStepNamingTheFile) {
  TempDir dir;
  ASSERT_FALSE(dir.path().empty());
  fs::create_directories(dir.path() / "bin");
  const fs::path exe = dir.path() / "bin" / "usph";
  fs::copy_file(USPH_EXE, exe);
  const fs::path out = dir.path() / "out";
  const auto run = test_support::run_command("env -u USPH_PLUGIN_PATH '" + exe.string() + "' --plugin-path '" +
                                             USPH_PLUGIN_DIR + "' run '" + (test_dir / "mesh_sphere_3d.yaml").string() +
                                             "' --quiet --out '" + out.string() + "'");
  EXPECT_EQ(run.status, 1) << run.output;
  const std::string module = (dir.path() / USPH_MESH_MODULE_SUBDIR / "libusph_mesh.so").string();
  const std::string expected = "usph: error: surface meshes: cannot load " + module + ": " + module +
                               ": cannot open shared object file: No such file or directory; it is built and "
                               "installed with usph when OpenVDB is found (apt-get install libopenvdb-dev, then "
                               "rebuild), or leave output.mesh out of the scene";
  EXPECT_NE(run.output.find(expected), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(out / "frame_00000.vtu")) << "a frame was written";
  EXPECT_FALSE(fs::exists(out / "frame_00000.vtp")) << "a frame was written";
  EXPECT_FALSE(fs::exists(out / "mesh_ball_00000.obj")) << "a mesh was written";
  // `usph check` finds it as `run` does.
  const auto check = test_support::run_command("env -u USPH_PLUGIN_PATH '" + exe.string() + "' --plugin-path '" +
                                               USPH_PLUGIN_DIR + "' check '" +
                                               (test_dir / "mesh_sphere_3d.yaml").string() + "'");
  EXPECT_EQ(check.status, 1) << check.output;
  EXPECT_NE(check.output.find(expected), std::string::npos) << check.output;
}

}  // namespace
