// Fluid parameters: a speed of sound too low for the fluid's depth is warned about with the expected compression;
// a rest density out of range is a scene error naming file, line and range.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "scene_runner.hpp"

namespace {

std::string write_scene(const std::string& name, const std::string& water, const std::string& use = "water") {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << "scene: {dimensions: 2, end: 0.01, particle_spacing: 0.05}\n"
                         "behaviors:\n"
                         "  gravity: {plugin: gravity, g: [0, -9.81]}\n"
                         "  water: {plugin: fluid, " + water + "}\n"
                         "sets:\n"
                         "  column: {shape: {box: {min: [0, 0], max: [0.5, 1]}}, behaviors: [gravity, " + use + "]}\n";
  return path;
}

}  // namespace

TEST(FluidParameters, LowSpeedOfSoundWarnsWithTheExpectedCompression) {
  auto run = validation::load(write_scene("low_c.yaml", "speed_of_sound: 5"), 0.05);
  std::vector<std::string> warnings;
  run->sim->set_log([&](int level, const std::string& msg) {
    if (level == USPH_LOG_WARNING) warnings.push_back(msg);
  });
  run->sim->setup();
  ASSERT_EQ(warnings.size(), 1u);
  // g H / c^2 = 9.81 * 1 / 25 = 39 %; 1 % needs c >= sqrt(9.81 / 0.01) = 31.3 m/s.
  EXPECT_EQ(warnings[0], "[fluid] speed_of_sound 5.000000 m/s is low for a fluid 1.000000 m deep: expect about "
                         "39.240000 % compression at rest (1 % needs c >= 31.320920 m/s)");
}

TEST(FluidParameters, DerivedSpeedOfSoundIsNotWarnedAbout) {
  auto run = validation::load(write_scene("derived_c.yaml", "rest_density: 1000"), 0.05);
  int warnings = 0;
  run->sim->set_log([&](int level, const std::string&) { warnings += level == USPH_LOG_WARNING; });
  run->sim->setup();
  EXPECT_EQ(warnings, 0);
}

// A fluid that is not there at setup (its weight follows a channel, as a melting solid's follows temperature; here
// the mass, 2.5 kg, below the track's range) has no height to derive c from: the warning says so and what to do.
// With speed_of_sound given, nothing is said.
TEST(FluidParameters, AFluidAbsentAtSetupWarnsThatItsSpeedOfSoundIsGuessed) {
  const std::string fade_in = "{use: water, weight: [[3, 0], [4, 1]], driver: mass}";
  auto run = validation::load(write_scene("absent_c.yaml", "rest_density: 1000", fade_in), 0.05);
  std::vector<std::string> warnings;
  run->sim->set_log([&](int level, const std::string& msg) {
    if (level == USPH_LOG_WARNING) warnings.push_back(msg);
  });
  run->sim->setup();
  ASSERT_EQ(warnings.size(), 1u);
  // 10 sqrt(2 g d) with d = 0.05 m: 9.904544 m/s.
  EXPECT_EQ(warnings[0], "[fluid] no particle carries this fluid at setup (it appears later, as a melting solid does), so "
                         "the speed of sound derived from the fluid's height uses one particle spacing: c = 9.904544 m/s; "
                         "give speed_of_sound for a fluid that is not there at the start");
  auto given = validation::load(write_scene("absent_given_c.yaml", "speed_of_sound: 40", fade_in), 0.05);
  int later = 0;
  given->sim->set_log([&](int level, const std::string&) { later += level >= USPH_LOG_INFO; });
  given->sim->setup();
  EXPECT_EQ(later, 0);
}

TEST(FluidParameters, NonPositiveRestDensityIsASceneErrorWithItsRange) {
  const std::string path = write_scene("zero_rho.yaml", "rest_density: 0");
  try {
    validation::load(path, 0.05);
    FAIL() << "expected a scene error";
  } catch (const usph::host::SceneError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":4:40: error: 'rest_density' = 0 of behavior 'water' is out of range: "
                                            "expected a value in [1, 100000] kg/m^3");
  }
}
