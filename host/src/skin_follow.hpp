// skin_follow.csv: how closely a fluid follows an animated character (the paper's Fig. 4), one row per frame:
// time, the skinned set, the followers (particles of every set that is neither a boundary, nor kinematic, nor an
// overlapping control set), how many are inside the posed skin, how many within one support H of it (inside or
// at most H from its surface), and that share. Written whole at every frame (temporary + rename).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "scene.hpp"

namespace usph::host {

struct SkinnedMotion;

class SkinFollow {
 public:
  // Inactive when no set of the scene has `kinematic: {skin: true}` (the first such set is measured). A resumed
  // run keeps the rows of the file in `dir` up to resume_time (s) and writes on.
  SkinFollow(const SceneSpec& scene, const core::Simulation& sim, const std::filesystem::path& dir,
             double resume_time = -1.0);
  ~SkinFollow();
  bool active() const { return motion_ != nullptr; }
  // Measures the particles now (at sim.time()) and rewrites the file.
  void record(const core::Simulation& sim);
  // "skin_follow.csv: ... mean and lowest share over the frames".
  std::string summary() const;
  std::filesystem::path file() const { return dir_ / "skin_follow.csv"; }

 private:
  std::shared_ptr<const SkinnedMotion> motion_;
  std::string skin_set_;
  std::vector<uint8_t> follower_set_;  // per set of the simulation
  std::filesystem::path dir_;
  std::string rows_;
};

}  // namespace usph::host
