// `usph run` output: .vtp frames readable by VTK itself, a .pvd listing every frame, stats.csv with its exact
// header and one row per frame and set, and nothing else left in the output folder.
#include <stdlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../common/command.hpp"
#include "../common/temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path test_dir = fs::path(USPH_SOURCE_DIR) / "tests" / "output";
// Debian's interpreter with python3-vtk9; the `python3` on PATH may be a pyenv without vtk.
const char* const system_python = "/usr/bin/python3";

using test_support::CommandResult;
CommandResult run(const std::string& cmd) { return test_support::run_command(cmd); }

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string field;
  std::stringstream ss(s);
  while (std::getline(ss, field, sep)) out.push_back(field);
  if (!s.empty() && s.back() == sep) out.emplace_back();  // getline drops a trailing empty field
  return out;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct TempDir : test_support::TempDir {
  TempDir() : test_support::TempDir("usph-output-test") {}
};

struct FreeFall {
  std::string scene;
  int dims;
  int particles;  // lattice points of the scene's box at its spacing
  int frames;     // written frames, the initial one included: end * fps + 1
  std::array<double, 3> v0, g;
};

// The two scenes in tests/output; their particle counts follow from box size / spacing per axis.
const FreeFall scenes[] = {
    {"freefall_2d.yaml", 2, 4 * 3, 6, {0.5, 0.0, 0.0}, {0.0, -9.81, 0.0}},
    {"freefall_3d.yaml", 3, 2 * 3 * 4, 5, {0.3, -0.2, 1.0}, {0.0, 0.0, -9.81}},
};

// gtest prints a parameter with this; without it, the struct's bytes.
void PrintTo(const FreeFall& s, std::ostream* os) { *os << s.scene; }

double free_fall_speed(const FreeFall& s, double t) {
  double v2 = 0.0;
  for (int a = 0; a < s.dims; ++a) v2 += std::pow(s.v0[size_t(a)] + s.g[size_t(a)] * t, 2);
  return std::sqrt(v2);
}

std::string frame_name(int k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%05d.vtp", k);
  return buf;
}

class RunOutput : public ::testing::TestWithParam<FreeFall> {
 protected:
  // Runs the scene into tmp/out from tmp as working folder, so stray files anywhere in tmp show up.
  void SetUp() override {
    ASSERT_FALSE(tmp_.path().empty()) << "mkdtemp failed";
    out_ = tmp_.path() / "out";
    const FreeFall& s = GetParam();
    const CommandResult r = run("cd " + quoted(tmp_.path()) + " && env -u USPH_PLUGIN_PATH '" USPH_EXE "' run " +
                                quoted(test_dir / s.scene) + " --out " + quoted(out_) + " --threads 1 --quiet");
    ASSERT_EQ(r.status, 0) << r.output;
  }
  TempDir tmp_;
  fs::path out_;
};

TEST_P(RunOutput, CheckReportsTheSceneParticleCount) {
  const FreeFall& s = GetParam();
  const CommandResult r = run("cd " + quoted(test_dir) + " && env -u USPH_PLUGIN_PATH '" USPH_EXE "' check " + s.scene);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(": ok: " + std::to_string(s.dims) + "D, " + std::to_string(s.particles) + " particles"),
            std::string::npos)
      << r.output;
}

TEST_P(RunOutput, FolderHoldsOnlyFramesSeriesAndStats) {
  const FreeFall& s = GetParam();
  std::set<std::string> expected = {"particles.pvd", "stats.csv", "run.yaml"};
  for (int k = 0; k < s.frames; ++k) expected.insert(frame_name(k));
  std::set<std::string> found;
  for (const auto& e : fs::directory_iterator(out_)) found.insert(e.path().filename().string());
  EXPECT_EQ(found, expected) << "leftover temporary or unexpected files in " << out_;
  std::set<std::string> top;
  for (const auto& e : fs::directory_iterator(tmp_.path())) top.insert(e.path().filename().string());
  EXPECT_EQ(top, std::set<std::string>{"out"}) << "usph wrote outside --out";
}

// A shorter rerun into the same folder leaves only its own frames: the earlier run's later frames (and its series,
// stats and run.yaml, rewritten) go, files that are not the run's own names stay.
TEST_P(RunOutput, ShorterRerunRemovesTheEarlierRunsLaterFramesOnly) {
  const FreeFall& s = GetParam();
  std::ofstream(out_ / "notes.txt") << "mine\n";
  std::ofstream(out_ / "frame_1.vtp") << "not a name usph writes\n";
  const CommandResult r = run("cd " + quoted(tmp_.path()) + " && env -u USPH_PLUGIN_PATH '" USPH_EXE "' run " +
                              quoted(test_dir / s.scene) + " --out " + quoted(out_) + " --threads 1 --end 0.1");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("usph: removed " + std::to_string(s.frames + 3) + " files of an earlier run from " +
                          out_.string() + "\n"),
            std::string::npos)
      << r.output;
  std::set<std::string> expected = {"particles.pvd", "stats.csv", "run.yaml", "notes.txt", "frame_1.vtp"};
  for (int k = 0; k <= 2; ++k) expected.insert(frame_name(k));  // 0.1 s at 20 frames/s
  std::set<std::string> found;
  for (const auto& e : fs::directory_iterator(out_)) found.insert(e.path().filename().string());
  EXPECT_EQ(found, expected);
  EXPECT_EQ(split(read_file(out_ / "stats.csv"), '\n').size(), 1u + 3u + 1u) << "header, 3 frames, final newline";
}

TEST_P(RunOutput, SeriesListsEveryFrameInOrderWithItsTime) {
  const FreeFall& s = GetParam();
  const std::string pvd = read_file(out_ / "particles.pvd");
  const std::regex entry(R"re(<DataSet timestep="([^"]*)" group="" part="0" file="([^"]*)"/>)re");
  std::vector<std::pair<double, std::string>> listed;
  for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), entry); it != std::sregex_iterator(); ++it)
    listed.emplace_back(std::stod((*it)[1]), (*it)[2]);
  ASSERT_EQ(int(listed.size()), s.frames) << pvd;
  for (int k = 0; k < s.frames; ++k) {
    EXPECT_EQ(listed[size_t(k)].second, frame_name(k));
    EXPECT_NEAR(listed[size_t(k)].first, k / 20.0, 1e-12) << "fps 20";  // both scenes write 20 frames/s
    EXPECT_TRUE(fs::exists(out_ / listed[size_t(k)].second));
  }
}

TEST_P(RunOutput, StatsHaveHeaderOneRowPerFrameAndExactFreeFallSpeed) {
  const FreeFall& s = GetParam();
  std::ifstream in(out_ / "stats.csv");
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "time,set,count,min_x,min_y,min_z,max_x,max_y,max_z,kinetic_energy,max_speed,mean_density_error,"
                  "max_density_error,mean_weight.gravity");
  int rows = 0;
  while (std::getline(in, line)) {
    const auto f = split(line, ',');
    ASSERT_EQ(f.size(), 14u) << line;
    EXPECT_EQ(f[13], "1") << "the block carries gravity with weight 1";
    const double t = std::stod(f[0]);
    EXPECT_NEAR(t, rows / 20.0, 1e-12) << line;
    EXPECT_EQ(f[1], "block");
    EXPECT_EQ(std::stoi(f[2]), s.particles);
    // z extent: empty in 2D, present in 3D.
    EXPECT_EQ(f[5].empty(), s.dims == 2) << line;
    EXPECT_EQ(f[8].empty(), s.dims == 2) << line;
    for (int c : {3, 4, 6, 7}) EXPECT_FALSE(f[size_t(c)].empty()) << "column " << c << ": " << line;
    // Symplectic Euler adds dt g each step, so under constant g the velocity is exact up to rounding and the
    // 10 significant digits stats.csv prints.
    const double expect = free_fall_speed(s, t);
    EXPECT_NEAR(std::stod(f[10]), expect, 1e-9 * expect) << "max_speed at t = " << t;
    // No density pass runs in a gravity-only scene, so there is no density error to report.
    EXPECT_TRUE(f[11].empty() && f[12].empty()) << line;
    ++rows;
  }
  EXPECT_EQ(rows, s.frames) << "one row per frame (initial included) for the single set";
}

TEST_P(RunOutput, VtkReadsEveryFrameWithCountAndPointArrays) {
  const FreeFall& s = GetParam();
  if (run(std::string(system_python) + " -c 'import vtkmodules.vtkIOXML'").status != 0)
    GTEST_SKIP() << system_python << " cannot import vtk (install Debian's python3-vtk9)";
  std::string cmd = std::string(system_python) + " " + quoted(test_dir / "read_vtp.py");
  for (int k = 0; k < s.frames; ++k) cmd += " " + quoted(out_ / frame_name(k));
  const CommandResult r = run(cmd);
  if (r.status == 77) GTEST_SKIP() << r.output;
  ASSERT_EQ(r.status, 0) << r.output;
  // Group the script's lines per file.
  std::vector<std::map<std::string, std::string>> frames;
  std::vector<std::set<std::string>> arrays;
  std::istringstream lines(r.output);
  for (std::string l; std::getline(lines, l);) {
    const size_t sp = l.find(' ');
    const std::string key = l.substr(0, sp), value = sp == std::string::npos ? "" : l.substr(sp + 1);
    if (key == "file") {
      frames.emplace_back();
      arrays.emplace_back();
    }
    ASSERT_FALSE(frames.empty()) << r.output;
    if (key == "array")
      arrays.back().insert(value.substr(0, value.find(' ')));
    else
      frames.back()[key] = value;
  }
  ASSERT_EQ(int(frames.size()), s.frames) << r.output;
  const std::string n = std::to_string(s.particles);
  for (int k = 0; k < s.frames; ++k) {
    SCOPED_TRACE(frame_name(k));
    EXPECT_EQ(frames[size_t(k)]["points"], n);
    for (const char* name : {"velocity", "acceleration", "mass", "density", "pressure", "set_index", "global_id"})
      EXPECT_TRUE(arrays[size_t(k)].count(name)) << "point data lacks '" << name << "'";
    // Every particle once, ids 0..N-1, all in set 0.
    EXPECT_EQ(frames[size_t(k)]["global_ids"], "0 " + std::to_string(s.particles - 1) + " " + n);
    EXPECT_EQ(frames[size_t(k)]["set_indices"], "0");
    // Full double precision in the binary frames: the exact free-fall speed to rounding.
    const double expect = free_fall_speed(s, k / 20.0);
    EXPECT_NEAR(std::stod(frames[size_t(k)]["max_speed"]), expect, 1e-12 * expect);
  }
}

INSTANTIATE_TEST_SUITE_P(FreeFall, RunOutput, ::testing::ValuesIn(scenes),
                         [](const ::testing::TestParamInfo<FreeFall>& info) {
                           return "dims" + std::to_string(info.param.dims);
                         });

}  // namespace
