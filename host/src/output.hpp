// Run output: VTK XML PolyData frames (.vtp, binary appended, every output channel), the .pvd series, and
// stats.csv (one row per frame and set). Every file is written to a temporary name and renamed into place, so a
// killed run never leaves a torn file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "usph/core/simulation.hpp"

namespace usph::host {

// Writes `content` to `path` atomically (temporary file in the same folder, then rename). Throws on failure.
// durable: the file and then its folder are flushed to disk (fsync) too, so that a machine that goes down right
// after keeps it (checkpoints); frames need only survive a killed process, which the rename alone gives.
void write_file_atomically(const std::filesystem::path& path, const std::string& content, bool durable = false);

class FrameWriter {
 public:
  FrameWriter(std::filesystem::path dir, bool vtk);
  // Removes what an earlier run left in the folder that this run will not rewrite: files matching the run's own
  // names only (frame_NNNNN.vtp, particles.pvd, stats.csv and their temporaries); returns how many.
  int remove_earlier_run();
  // A resumed run (checkpoint.cpp): removes the temporaries a killed run left and every frame or mesh file past
  // frame `last` (the resumed run writes them again); returns how many files it removed.
  int tidy_for_resume(int last);
  // What the series and stats.csv hold so far, as bytes for a checkpoint, and back.
  std::string save_state() const;
  void restore_state(const std::string& bytes);
  // Writes frame `index` at the simulation's current time and appends its stats rows.
  void write(const core::Simulation& sim, int index);
  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path series_file() const { return dir_ / "particles.pvd"; }
  // What a person opens: the .pvd series, or stats.csv when the scene writes no frames (format: none).
  std::filesystem::path main_output() const { return vtk_ ? series_file() : dir_ / "stats.csv"; }

 private:
  std::string frame_name(int index) const;
  void write_vtp(const core::Simulation& sim, const std::filesystem::path& file) const;
  void append_stats(const core::Simulation& sim);
  // The stats.csv header: fixed columns, then mean_weight.BEHAVIOR for each behavior of the scene.
  static std::string stats_header(const core::Simulation& sim);
  std::filesystem::path dir_;
  bool vtk_;
  std::vector<std::pair<double, std::string>> frames_;
  std::string stats_;
};

}  // namespace usph::host
