// `usph render`: PNGs of the requested size whose fluid-coloured pixels cover the fluid's projected area within
// 10 % (a 2D column seen by the fitted camera, a 3D ball through the scene's orthographic camera), and clear
// errors for a folder that is not a run, a quantity the frames lack, and --movie without ffmpeg.
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "../common/command.hpp"
#include "../common/temp_dir.hpp"
#include "frame_reader.hpp"
#include "image.hpp"
#include "render_command.hpp"
#include "splat_renderer.hpp"

namespace fs = std::filesystem;
using namespace usph::render;

namespace {

const fs::path test_dir = fs::path(USPH_SOURCE_DIR) / "tests" / "output";

struct TempDir : test_support::TempDir {
  TempDir() : test_support::TempDir("usph-render-test") {}
};

test_support::CommandResult usph(const std::string& args) { return test_support::run_command(std::string(USPH_EXE) + " " + args); }

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// Pixels of exactly colour c left of the colour bar.
long count_colour(const Image& img, Rgb c) {
  long n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < plot_width(img.width); ++x) n += img.at(x, y) == c;
  return n;
}

// Pixels below the text lines, left of the colour bar, that are neither background nor text: what was drawn.
long count_drawn(const Image& img) {
  long n = 0;
  for (int y = 60; y < img.height; ++y)
    for (int x = 0; x < plot_width(img.width); ++x) n += img.at(x, y) != background && img.at(x, y) != text_colour;
  return n;
}

TEST(Render, ColumnPictureHasTheRequestedSizeAndCoversTheColumnsArea) {
  TempDir run;
  auto r = usph("run " + q(test_dir / "render_column_2d.yaml") + " --quiet --out " + q(run.path()));
  ASSERT_EQ(r.status, 0) << r.output;
  r = usph("render " + q(run.path()) + " --frame 0 --size 800x500 --color weight:fluid");
  ASSERT_EQ(r.status, 0) << r.output;
  const Image img = read_png(run.path() / "render" / "render_00000.png");
  EXPECT_EQ(img.width, 800);
  EXPECT_EQ(img.height, 500);
  // The command fits its camera to frame 0's particles; the same fit here gives the pixels per metre.
  const Frame f = read_frame(run.path() / "frame_00000.vtp");
  Bounds b;
  for (int64_t i = 0; i < f.count; ++i)
    for (int a = 0; a < 3; ++a) {
      b.lo[size_t(a)] = std::min(b.lo[size_t(a)], f.position[size_t(i) * 3 + size_t(a)]);
      b.hi[size_t(a)] = std::max(b.hi[size_t(a)], f.position[size_t(i) * 3 + size_t(a)]);
    }
  const Camera cam = fit_camera(2, b, plot_width(800), 500, {0, 1, 0});
  const double expected = 1.0 * 0.5 * cam.scale * cam.scale;
  const long fluid = count_colour(img, colormap(1.0));  // weight 1 is the top of the map
  EXPECT_NEAR(double(fluid) / expected, 1.0, 0.10) << fluid << " pixels, expected " << expected;
  std::printf("column: %ld fluid pixels for %.0f expected (%+.1f %%)\n", fluid, expected, 100.0 * (fluid / expected - 1.0));
}

TEST(Render, BallThroughTheScenesOrthographicCameraIsADiscOfItsRadius) {
  TempDir run;
  auto r = usph("run " + q(test_dir / "render_ball_3d.yaml") + " --quiet --out " + q(run.path()));
  ASSERT_EQ(r.status, 0) << r.output;
  r = usph("render " + q(run.path()) + " --frame 1 --size 640x480 --out " + q(run.path() / "pictures"));
  ASSERT_EQ(r.status, 0) << r.output;
  const Image img = read_png(run.path() / "pictures" / "render_00001.png");
  ASSERT_EQ(img.width, 640);
  ASSERT_EQ(img.height, 480);
  // Shaded spheres: every pixel below the text lines that is neither background nor text is the ball.
  const long ball = count_drawn(img);
  const double pixels_per_metre = 480 / 1.0, R = 0.2;
  const double expected = std::numbers::pi * R * R * pixels_per_metre * pixels_per_metre;
  EXPECT_NEAR(double(ball) / expected, 1.0, 0.10) << ball << " pixels, expected " << expected;
  std::printf("ball: %ld pixels for %.0f expected (%+.1f %%)\n", ball, expected, 100.0 * (ball / expected - 1.0));
}

TEST(Render, TruncatedFrameIsRefusedWithItsFileName) {
  TempDir run;
  auto r = usph("run " + q(test_dir / "render_ball_3d.yaml") + " --quiet --out " + q(run.path()));
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path frame = run.path() / "frame_00001.vtp";
  fs::resize_file(frame, fs::file_size(frame) / 2);
  try {
    read_frame(frame);
    FAIL() << "a truncated frame was read";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(frame.string() + ": DataArray '", 0), 0u) << what;
    EXPECT_NE(what.find("(truncated?)"), std::string::npos) << what;
  }
  r = usph("render " + q(run.path()) + " --frame 1");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("usph: error: " + frame.string() + ": DataArray '"), std::string::npos) << r.output;
}

TEST(Render, FolderWithoutARunSaysWhatItLacks) {
  TempDir empty;
  const auto r = usph("render " + q(empty.path()));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("usph: error: " + (empty.path() / "run.yaml").string() + " not found: is " + empty.path().string() +
                          " the output folder of `usph run` (it holds run.yaml, particles.pvd and the frames)?"),
            std::string::npos)
      << r.output;
}

TEST(Render, QuantityTheFramesLackListsTheOnesTheyHave) {
  TempDir run;
  auto r = usph("run " + q(test_dir / "render_ball_3d.yaml") + " --quiet --out " + q(run.path()));
  ASSERT_EQ(r.status, 0) << r.output;
  r = usph("render " + q(run.path()) + " --color temperature");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("usph: error: frame frame_00000.vtp has no 'temperature' to colour by (it has velocity, "),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("density"), std::string::npos) << r.output;
}

TEST(Render, MovieWithoutFfmpegNamesTheDebianPackageAndKeepsThePictures) {
  TempDir run;
  auto r = usph("run " + q(test_dir / "render_ball_3d.yaml") + " --quiet --out " + q(run.path()));
  ASSERT_EQ(r.status, 0) << r.output;
  r = test_support::run_command("env PATH=/nonexistent " + std::string(USPH_EXE) + " render " + q(run.path()) + " --movie");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("usph: error: --movie needs ffmpeg, which is not on PATH: install the Debian package "
                          "(apt-get install ffmpeg) and run again; the PNG frames are in " +
                          (run.path() / "render").string()),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::exists(run.path() / "render" / "render_00001.png"));
}

// Drawing every frame again first removes an earlier rendering's pictures; other files in the folder stay.
TEST(Render, RenderingEveryFrameAgainReplacesTheEarlierPictures) {
  TempDir run;
  auto r = usph("run " + q(test_dir / "render_ball_3d.yaml") + " --quiet --out " + q(run.path()));
  ASSERT_EQ(r.status, 0) << r.output;
  fs::create_directories(run.path() / "render");
  std::ofstream(run.path() / "render" / "render_00007.png") << "stale";
  std::ofstream(run.path() / "render" / "notes.txt") << "mine";
  r = usph("render " + q(run.path()) + " --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(fs::exists(run.path() / "render" / "render_00007.png"));
  EXPECT_TRUE(fs::exists(run.path() / "render" / "notes.txt"));
  EXPECT_TRUE(fs::exists(run.path() / "render" / "render_00001.png"));
}

TEST(Render, MovieWithFfmpegHasEveryFrameAtTheRunsFrameRate) {
  if (find_on_path("ffmpeg").empty() || find_on_path("ffprobe").empty())
    GTEST_SKIP() << "ffmpeg is not installed (Debian package ffmpeg)";
  TempDir run;
  auto r = usph("run " + q(test_dir / "render_column_2d.yaml") + " --quiet --end 0.005 --out " + q(run.path()));
  ASSERT_EQ(r.status, 0) << r.output;
  r = usph("render " + q(run.path()) + " --movie --size 320x201 --quiet");  // an odd height is padded to even
  ASSERT_EQ(r.status, 0) << r.output;
  r = test_support::run_command("ffprobe -v error -show_entries stream=width,height,nb_frames,r_frame_rate -of csv " +
                                q(run.path() / "render" / "movie.mp4"));
  EXPECT_EQ(r.output, "stream,320,202,1000/1,6\n");  // frames 0 to 5 at the scene's 1000 fps
  for (const auto& e : fs::directory_iterator(run.path() / "render"))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}


// --hide leaves a set out of the picture (the ball's only set: nothing but background and text remains), and an
// unknown set name is an error listing the run's sets.
TEST(Render, HiddenSetIsNotDrawnAndAnUnknownOneIsNamed) {
  TempDir run;
  auto r = usph("run " + q(test_dir / "render_ball_3d.yaml") + " --quiet --out " + q(run.path()));
  ASSERT_EQ(r.status, 0) << r.output;
  r = usph("render " + q(run.path()) + " --frame 1 --size 640x480 --hide ball");
  ASSERT_EQ(r.status, 0) << r.output;
  const Image img = read_png(run.path() / "render" / "render_00001.png");
  EXPECT_EQ(count_drawn(img), 0);
  r = usph("render " + q(run.path()) + " --hide balls");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("usph: error: --hide balls: the run has no set of that name (its sets: ball)"), std::string::npos)
      << r.output;
}

}  // namespace
