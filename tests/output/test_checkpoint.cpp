// Checkpoints and resume: a run killed with SIGKILL mid-frame, or stopped by SIGINT, and resumed from its newest
// checkpoint writes frames, .pvd and stats.csv byte for byte equal to an uninterrupted run's (same thread count),
// leaves no temporary behind, and a checkpoint of another scene or build, or a damaged one, is refused by name.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "../common/command.hpp"
#include "../common/temp_dir.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace {

const fs::path scene = fs::path(USPH_SOURCE_DIR) / "tests" / "output" / "checkpoint_2d.yaml";

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

std::string run_line(const fs::path& out, const std::string& extra = "") {
  return std::string(USPH_EXE) + " run " + quoted(scene) + " --out " + quoted(out) + " --quiet --threads 2 " + extra;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

std::vector<fs::path> checkpoints_in(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (std::regex_match(e.path().filename().string(), std::regex(R"(checkpoint_\d{10}\.usph)"))) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// The uninterrupted run every resumed one is compared with, made once.
const fs::path& reference_run() {
  static test_support::TempDir dir("usph-ckpt-ref");
  static const bool made = [] {
    const auto r = test_support::run_command(run_line(dir.path() / "run"));
    EXPECT_EQ(r.status, 0) << r.output;
    return r.status == 0;
  }();
  EXPECT_TRUE(made);
  return dir.path();
}

// Every frame, the .pvd and stats.csv of `dir` equal the reference run's, byte for byte, and run.yaml too when
// the run was of the same scene file (it names the scene); no temporary is left.
void expect_same_as_reference(const fs::path& dir, bool same_scene_file = true) {
  const fs::path ref = reference_run() / "run";
  int compared = 0;
  for (const auto& e : fs::directory_iterator(ref)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("checkpoint_", 0) == 0) continue;  // they hold wall-clock timings
    if (name == "run.yaml" && !same_scene_file) continue;
    ASSERT_TRUE(fs::exists(dir / name)) << name << " missing after the resume";
    EXPECT_TRUE(read_file(e.path()) == read_file(dir / name)) << name << " differs from the uninterrupted run's";
    ++compared;
  }
  EXPECT_EQ(compared, 9 + 2 + (same_scene_file ? 1 : 0));  // frames 0..8, particles.pvd, stats.csv, run.yaml
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "left behind: " << e.path();
}

// Starts `usph run` in the background (output to `log`), waits for its first checkpoint, signals it, waits.
// Returns the exit status (128 + signal when it died of one) and whether it was still running when signalled.
struct Stopped {
  int status = -1;
  bool stopped_early = false;
};
Stopped run_and_signal(const fs::path& out, const fs::path& log, int sig) {
  const std::string cmd = run_line(out) + " > " + quoted(log) + " 2>&1";
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  // exec replaces the shell, so the signal reaches usph itself.
  const std::string exec_cmd = "exec " + cmd;
  argv[2] = exec_cmd.c_str();
  pid_t pid = 0;
  if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0) return {};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while ((!fs::exists(out) || checkpoints_in(out).empty()) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  // Some steps into the next frame, so the kill lands mid-frame.
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  Stopped s;
  s.stopped_early = !fs::exists(out / "frame_00008.vtp");
  ::kill(pid, sig);
  int st = 0;
  ::waitpid(pid, &st, 0);
  s.status = WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? 128 + WTERMSIG(st) : -1;
  return s;
}

TEST(Checkpoint, RunKilledMidFrameResumesBitIdentical) {
  reference_run();
  test_support::TempDir dir("usph-ckpt-kill");
  const fs::path out = dir.path() / "run";
  const Stopped s = run_and_signal(out, dir.path() / "log.txt", SIGKILL);
  ASSERT_TRUE(s.stopped_early) << "the run finished before the kill; nothing was tested";
  EXPECT_EQ(s.status, 128 + SIGKILL);
  const auto r = test_support::run_command(run_line(out, "--resume"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("usph: resuming from " + out.string() + "/checkpoint_"), std::string::npos) << r.output;
  expect_same_as_reference(out);
}

TEST(Checkpoint, SigintWritesACheckpointSaysHowToResumeAndExits130) {
  reference_run();
  test_support::TempDir dir("usph-ckpt-int");
  const fs::path out = dir.path() / "run";
  const Stopped s = run_and_signal(out, dir.path() / "log.txt", SIGINT);
  ASSERT_TRUE(s.stopped_early);
  EXPECT_EQ(s.status, 130);
  const std::string log = read_file(dir.path() / "log.txt");
  EXPECT_TRUE(std::regex_search(log, std::regex(R"(usph: interrupted by SIGINT at t = [0-9.e-]+ s \(frame \d of 8 written\); state saved to .*/checkpoint_\d{10}\.usph)"))) << log;
  EXPECT_NE(log.find("usph: resume with: usph run " + scene.string() + " --resume " + out.string()), std::string::npos) << log;
  // 908 at the start, and the jet's emitter adds 4 every 0.02 s from 0.05 s on.
  EXPECT_TRUE(std::regex_search(log, std::regex(R"(usph: interrupted: 9\d\d particles, \d+ steps)"))) << log;
  const auto r = test_support::run_command(std::string(USPH_EXE) + " run " + quoted(scene) + " --resume " + quoted(out) + " --quiet --threads 2");
  ASSERT_EQ(r.status, 0) << r.output;
  expect_same_as_reference(out);
}

// every_seconds pauses the run between steps, mid-frame, to write a checkpoint: the run's output is unchanged by
// it, and a run resumed from such a checkpoint writes the same output again.
TEST(Checkpoint, ClockCheckpointsMidFrameChangeNothingAndResume) {
  test_support::TempDir dir("usph-ckpt-clock");
  std::string text = read_file(scene);
  text.replace(text.find("{every_frames: 2, keep: 2}"), 26, "{every_seconds: 0.05, keep: 50}");
  const fs::path clock_scene = dir.path() / "clock.yaml";
  write_bytes(clock_scene, text);
  const fs::path out = dir.path() / "run";
  const std::string line = std::string(USPH_EXE) + " run " + quoted(clock_scene) + " --out " + quoted(out) + " --quiet --threads 2";
  const auto r = test_support::run_command(line);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto files = checkpoints_in(out);
  ASSERT_GE(files.size(), 2u) << "a one-second run should pause for a checkpoint every 0.05 s of wall clock";
  expect_same_as_reference(out, false);
  // Resume from the second: everything after it is written again, byte-equal.
  for (size_t k = 2; k < files.size(); ++k) fs::remove(files[k]);
  const auto again = test_support::run_command(line + " --resume");
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("usph: resuming from " + files[1].string()), std::string::npos) << again.output;
  expect_same_as_reference(out, false);
}

TEST(Checkpoint, KeepsTheNewestTwo) {
  const auto files = checkpoints_in(reference_run() / "run");
  ASSERT_EQ(files.size(), 2u);
  // every_frames: 2 over 8 frames writes after frames 2, 4, 6 and 8; the last two stay.
  const auto r = test_support::run_command(std::string(USPH_EXE) + " run " + quoted(scene) + " --end 0.1 --out " +
                                           quoted(reference_run() / "short") + " --quiet --threads 2");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(checkpoints_in(reference_run() / "short").size(), 1u);
}

TEST(Checkpoint, ADamagedNewestIsSkippedForTheOneBefore) {
  test_support::TempDir dir("usph-ckpt-damaged");
  const fs::path out = dir.path() / "run";
  fs::copy(reference_run() / "run", out);
  auto files = checkpoints_in(out);
  ASSERT_EQ(files.size(), 2u);
  // The older checkpoint is after frame 6: remove the frames after it, as a run killed there would have left.
  for (const char* f : {"frame_00007.vtp", "frame_00008.vtp"}) fs::remove(out / f);
  const std::string newest = read_file(files.back());
  write_bytes(files.back(), newest.substr(0, newest.size() / 2));
  const auto r = test_support::run_command(run_line(out, "--resume"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("usph: warning: skipping " + files.back().string() + ": truncated or padded: the header gives "),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("usph: resuming from " + files.front().string()), std::string::npos) << r.output;
  expect_same_as_reference(out);
}

TEST(Checkpoint, RefusesACheckpointOfAnotherScene) {
  test_support::TempDir dir("usph-ckpt-scene");
  const fs::path out = dir.path() / "run";
  fs::copy(reference_run() / "run", out);
  std::string text = read_file(scene);
  text.replace(text.find("viscosity: 1.0e-6"), 17, "viscosity: 1.0e-3");
  const fs::path other = dir.path() / "other.yaml";
  write_bytes(other, text);
  const auto r = test_support::run_command(std::string(USPH_EXE) + " run " + quoted(other) + " --resume " + quoted(out) + " --quiet");
  EXPECT_EQ(r.status, 1) << r.output;
  const std::string newest = checkpoints_in(out).back().string();
  EXPECT_NE(r.output.find("usph: error: cannot resume from " + newest + ": it was written for scene " + scene.string() + " (hash "),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("this is " + other.string() + " (hash "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Resume with the scene and build that wrote it, or start the run again without --resume"), std::string::npos);
}

// FNV-1a, as checkpoint.cpp hashes the body.
uint64_t fnv1a(const std::string& s, size_t from) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = from; i < s.size(); ++i) h = (h ^ static_cast<unsigned char>(s[i])) * 1099511628211ull;
  return h;
}

TEST(Checkpoint, RefusesACheckpointOfAnotherBuild) {
  test_support::TempDir dir("usph-ckpt-build");
  const fs::path out = dir.path() / "run";
  fs::copy(reference_run() / "run", out);
  const fs::path file = checkpoints_in(out).back();
  std::string bytes = read_file(file);
  // The documented layout (checkpoint.hpp): 28 header bytes, then the scene file (length-prefixed), its hash, end,
  // fps and the build hash. Another build is emulated by another build hash, with the body's hash made to match.
  uint64_t name_length = 0;
  std::memcpy(&name_length, bytes.data() + 28, 8);
  const size_t at = 28 + 8 + size_t(name_length) + 8 + 8 + 8;
  uint64_t build = 0;
  std::memcpy(&build, bytes.data() + at, 8);
  build ^= 0x5a5a5a5a5a5a5a5aull;
  std::memcpy(bytes.data() + at, &build, 8);
  const uint64_t h = fnv1a(bytes, 28);
  std::memcpy(bytes.data() + 20, &h, 8);
  write_bytes(file, bytes);
  const auto r = test_support::run_command(run_line(out, "--resume"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex("usph: error: cannot resume from " + file.string() +
                                                     R"(: it was written by another build of usph \(executable hash [0-9a-f]{16}, this one [0-9a-f]{16}\)\.)")))
      << r.output;
}

TEST(Checkpoint, ResumeWithoutACheckpointSaysWhereItLooked) {
  test_support::TempDir dir("usph-ckpt-none");
  const auto r = test_support::run_command(run_line(dir.path(), "--resume"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("usph: error: no checkpoint to resume from in " + dir.path().string() +
                          " (checkpoint_NNNNNNNNNN.usph, written by output.checkpoint or when a run is interrupted)"),
            std::string::npos) << r.output;
}

}  // namespace
