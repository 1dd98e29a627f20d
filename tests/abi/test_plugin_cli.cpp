// What a plugin author sees from the `usph` command when a plugin is wrong: the exact message and exit code 2 for
// every plugin or descriptor failure (3 stays the code of a stopped simulation), `check` finding what `run` would
// refuse, one line for an error every chunk reports, and `plugins` listing channels and passes.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../common/command.hpp"

namespace fs = std::filesystem;

namespace {

using test_support::CommandResult;

CommandResult run_in(const fs::path& dir, const std::string& args) {
  return test_support::run_command("cd '" + dir.string() + "' && env -u USPH_PLUGIN_PATH '" USPH_EXE "' " + args);
}

size_t count_of(const std::string& haystack, const std::string& needle) {
  size_t n = 0;
  for (size_t at = haystack.find(needle); at != std::string::npos; at = haystack.find(needle, at + 1)) ++n;
  return n;
}

const std::string fixtures = USPH_FIXTURE_DIR;

// `usph check` must find what `usph run` finds: both exit 2 with exactly `expected`.
void expect_check_and_run_refuse(const fs::path& dir, const std::string& expected) {
  for (const char* cmd : {"check scene.yaml", "run scene.yaml --quiet"}) {
    const CommandResult r = run_in(dir, cmd);
    EXPECT_EQ(r.status, 2) << cmd;
    EXPECT_EQ(r.output, expected) << cmd;
  }
}

// A 2D scene in a fresh folder whose behaviors are `behaviors` (YAML lines under "behaviors:") and whose one set
// of nx x 4 particles uses `uses`; the fixture folder is on its plugin path.
fs::path scene(const std::string& name, const std::string& behaviors, const std::string& uses, int nx = 4) {
  const fs::path dir = fs::path(testing::TempDir()) / ("plugin_cli_" + name);
  fs::create_directories(dir);
  std::ofstream(dir / "scene.yaml") << "scene:\n"
                                       "  dimensions: 2\n"
                                       "  end: 0.1\n"
                                       "  particle_spacing: 0.1\n"
                                       "  output: {dir: out, format: none}\n"
                                       "  plugin_paths: ['" + fixtures + "']\n"
                                       "behaviors:\n" + behaviors +
                                       "sets:\n"
                                       "  blob: {shape: {box: {min: [0, 0], max: [" + std::to_string(0.1 * nx) +
                                       ", 0.4]}}, behaviors: [" + uses + "]}\n";
  return dir;
}

TEST(PluginCli, ChannelNamedLikeABuiltinIsRefusedWithExitCode2) {
  const fs::path dir = scene("builtin", "  drop: {plugin: abi_builtin_channel}\n", "drop");
  const std::string expected =
      "scene.yaml:8:18: error: behavior 'drop' (plugin 'abi_builtin_channel'): " + fixtures +
      "/abi_fx_builtin_channel.so: behavior 0 'abi_builtin_channel': channel 'density' is a built-in channel of the "
      "host (position, velocity, acceleration, mass, density, pressure, rest_density, set_index, global_id, pinned), which "
      "a behavior reads and writes through usph_pass_context; give the behavior's own channel a name of its own "
      "(prefix it with the behavior id)\n";
  expect_check_and_run_refuse(dir, expected);
}

TEST(PluginCli, CheckFindsAChannelDeclaredWithTwoShapesNamingBothBehaviorsAndLines) {
  const fs::path dir = scene("shapes", "  a: {plugin: abi_shape_a}\n  b: {plugin: abi_shape_b}\n", "a, b");
  const std::string expected =
      "scene.yaml:9:15: error: behavior 'b' (plugin abi_shape_b) declares channel 'abi_shared' as real x3, but "
      "behavior 'a' (plugin abi_shape_a, line 8) declares it as real x1: behaviors share a channel by name only "
      "with the same type and shape; rename the channel in one of the plugins\n";
  expect_check_and_run_refuse(dir, expected);
}

TEST(PluginCli, CheckCallsCreateAsRunDoes) {
  const fs::path dir = scene("create", "  bad: {plugin: abi_create_fails}\n", "bad");
  const std::string expected = "usph: error: behavior 'abi_create_fails' (" + fixtures +
                               "/abi_fx_create_fails.so) could not create its instance 'bad' (status 2)\n";
  expect_check_and_run_refuse(dir, expected);
}

TEST(PluginCli, DefaultOutsideItsRangeQuotesValueAndRange) {
  const fs::path dir = scene("default", "  bad: {plugin: abi_bad_default}\n", "bad");
  const CommandResult r = run_in(dir, "check scene.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.output, "scene.yaml:8:17: error: behavior 'bad' (plugin 'abi_bad_default'): " + fixtures +
                          "/abi_fx_bad_default.so: behavior 0 'abi_bad_default': property 'scale' default 5 is "
                          "outside its range [0, 1]\n");
}

// 30 x 40 = 1200 particles: several chunks, each of which throws; the message comes once, with the count.
TEST(PluginCli, AKernelThrowingInEveryChunkIsReportedOnceWithTheCount) {
  const fs::path dir = scene("throws", "  thrower: {plugin: abi_throw}\n", "thrower", 30);
  std::string text;
  {
    std::ifstream in(dir / "scene.yaml");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text.replace(text.find(", 0.4]"), 6, ", 4.0]");
  std::ofstream(dir / "scene.yaml") << text;
  const CommandResult r = run_in(dir, "run scene.yaml --quiet --threads 2");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(count_of(r.output, "boom"), 1u) << r.output;
  const std::string head = "usph: error: behavior 'abi_throw' (" + fixtures +
                           "/abi_fx_throws.so) failed in explode (stage forces) at t = 0 s: exception: boom (in ";
  const size_t at = r.output.find(head);
  ASSERT_NE(at, std::string::npos) << r.output;
  // "(in K of K chunks)": every chunk failed, and TBB decides how many chunks 1200 particles make (at least 5).
  int failed = 0, total = 0;
  ASSERT_EQ(std::sscanf(r.output.c_str() + at + head.size(), "%d of %d chunks)", &failed, &total), 2) << r.output;
  EXPECT_EQ(failed, total);
  EXPECT_GE(total, 5);
}

TEST(PluginCli, ANanThatComesBackStopsTheRunWithExitCode3NamingThePass) {
  const fs::path dir = scene("nan", "  poison: {plugin: abi_nan, nan_time: 0.02}\n", "poison");
  const CommandResult r = run_in(dir, "run scene.yaml --quiet");
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("pass 'poison' (stage forces) wrote non-finite values into acceleration x (16 in its "
                          "range) again on the retry from the same state"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(count_of(r.output, "rejected"), 1u) << r.output;
}

TEST(PluginCli, PluginsExitsWith2WhenAPluginOnThePathFailsToLoad) {
  const CommandResult r = run_in(fixtures, "--plugin-path '" + fixtures + "' plugins");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("failed to load: invalid descriptor: " + fixtures + "/abi_fx_builtin_channel.so"),
            std::string::npos)
      << r.output;
}

TEST(PluginCli, PluginsListsBuiltinsChannelsAndPasses) {
  const CommandResult r = run_in(fixtures, "plugins --json");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\"builtin_channels\": [\"position\", \"velocity\", \"acceleration\", \"mass\", \"density\", "
                          "\"pressure\", \"rest_density\", \"set_index\", \"global_id\", \"pinned\"]"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("{\"name\": \"fluid_volume\", \"type\": \"real\", \"components\": 1, \"flags\": "
                          "[\"persistent\"], \"unit\": \"m^3\", \"default\": 0"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("{\"name\": \"pressure_viscosity\", \"kind\": \"pair\", \"stage\": \"forces\"}"),
            std::string::npos)
      << r.output;
  const CommandResult text = run_in(fixtures, "plugins");
  EXPECT_NE(text.output.find("  channel fluid_xsph_dv [real x3, scratch, no_output, on_request, m/s]: "), std::string::npos)
      << text.output;
  EXPECT_NE(text.output.find("density (pair, density)"), std::string::npos) << text.output;
}

}  // namespace
