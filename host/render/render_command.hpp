// `usph render RUN_DIR`: every frame of a run (or one) to PNG, optionally joined into an mp4 by ffmpeg.
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace usph::render {

struct RenderOptions {
  std::filesystem::path run_dir;
  std::filesystem::path out_dir;  // empty: RUN_DIR/render
  std::string colour = "velocity";  // velocity | density | temperature | weight:BEHAVIOR
  int width = 960, height = 540;
  std::optional<int> frame;          // one frame by index (negative: from the end, -1 the last); all when empty
  std::string boundary = "auto";     // show | hide | auto (2D: shown; 3D: the walls seen from inside)
  std::vector<std::string> hide;     // sets not drawn (e.g. control particles inside the fluid they hold)
  double radius = 0.75;              // particle radius in spacings (0.75 covers a lattice seen face-on)
  std::optional<std::pair<double, double>> range;  // colour range; default: over the frames drawn
  bool movie = false;
  bool quiet = false;
};

// Returns the process exit code (0, or 1 with the reason on `err`).
int run_render(const RenderOptions& o, std::ostream& out, std::ostream& err);

// The first executable `name` on PATH, or empty.
std::filesystem::path find_on_path(const std::string& name);

}  // namespace usph::render
