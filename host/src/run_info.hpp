// run.yaml: what a run folder holds besides its frames (dimensions, spacing, the sets and which are boundaries,
// the scene's camera), written by `usph run` and read by `usph render` and tools/paraview/open_run.py.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "scene.hpp"

namespace usph::host {

struct RunInfo {
  struct Set {
    std::string name;
    bool boundary = false;
  };
  std::filesystem::path scene;
  int dimensions = 3;
  double spacing = 0.0, end = 0.0, fps = 30.0;
  std::vector<Set> sets;  // in set_index order
  std::array<double, 3> up{0.0, 1.0, 0.0};  // against the first gravity behavior's g; +y without one
  CameraSpec camera;
};

RunInfo run_info_of(const SceneSpec& scene);
// Written atomically to DIR/run.yaml.
void write_run_info(const RunInfo& info, const std::filesystem::path& dir);
// Reads DIR/run.yaml; throws std::runtime_error naming the file and what is missing or malformed.
RunInfo read_run_info(const std::filesystem::path& dir);

}  // namespace usph::host
