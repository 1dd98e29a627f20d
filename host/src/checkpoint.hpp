// Checkpoints: a run's whole state in one file, written atomically, and the run resumed from the newest valid one
// (`output: {checkpoint: ...}`, `usph run SCENE --resume [DIR]`, Ctrl-C).
//
// File format, version 1 (native byte order; a checkpoint is read back on the machine kind that wrote it):
//   bytes 0-7    magic "USPHCKPT"
//   bytes 8-11   uint32 format version (1)
//   bytes 12-19  uint64 body length B (the file is exactly 28 + B bytes)
//   bytes 20-27  uint64 FNV-1a hash of the body
//   body         length-prefixed fields (usph/state.hpp): the identity (scene file and the FNV-1a hash of its
//                bytes, end and fps as run, the usph build's hash (of its executable), each plugin's id, version,
//                file and hash), then where the run stands (the frame last written, time, steps), the output's own
//                state (the .pvd list, stats.csv so far) and the simulation's (Simulation::save_state).
// The loader checks magic, version, lengths and the hash before it parses anything, and every length as it goes.
//
// Thread-safety: one run uses these from its main thread.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "output.hpp"
#include "scene.hpp"

namespace usph::host {

// What a checkpoint must match to be resumed: the scene as run and the code that ran it.
struct RunIdentity {
  struct Plugin {
    std::string id, version, file;
    uint64_t hash = 0;
  };
  std::string scene_file;
  uint64_t scene_hash = 0;
  double end = 0.0, fps = 0.0;
  uint64_t build_hash = 0;  // of the usph executable
  std::vector<Plugin> plugins;
};

// Hashes the scene file, this executable and every plugin file the scene loaded (FNV-1a over their bytes).
RunIdentity identity_of(const SceneSpec& scene);
// Every difference between a checkpoint's identity and this run's, one clause each ("" when they agree).
std::string identity_differences(const RunIdentity& saved, const RunIdentity& ours);

// A checkpoint read back.
struct Checkpoint {
  std::filesystem::path file;
  RunIdentity identity;
  int64_t frame = 0;  // the frame last written before it
  double time = 0.0;
  int64_t steps = 0;
  std::string output_state, simulation_state;
};

class Checkpointer {
 public:
  Checkpointer(const SceneSpec& scene, std::filesystem::path dir, RunIdentity identity);
  // Writes DIR/checkpoint_<steps>.usph atomically, then removes all but the newest `keep`; returns its path.
  std::filesystem::path write(const core::Simulation& sim, const FrameWriter& writer, int64_t frame);
  // Whether the scene asks for one now: after frame `frame` (every_frames), or by the wall clock (every_seconds).
  bool due_after_frame(int64_t frame) const;
  bool due_by_clock() const;
  const std::filesystem::path& dir() const { return dir_; }

 private:
  CheckpointSpec spec_;
  std::filesystem::path dir_;
  RunIdentity identity_;
  double last_wall_ = 0.0;  // steady clock of the last checkpoint (or of the start)
  int keep_ = 2;
};

// The checkpoint files in `dir`, newest (most steps) first.
std::vector<std::filesystem::path> checkpoint_files(const std::filesystem::path& dir);
// Reads and checks one file; throws std::runtime_error naming the file and what is wrong with it.
Checkpoint read_checkpoint(const std::filesystem::path& file);
// The newest checkpoint in `dir` that reads back whole (a damaged one is skipped with a warning on `warn`) and
// matches `ours`. Throws std::runtime_error when there is none, or when the newest whole one is of another scene
// or build (naming every difference).
Checkpoint load_newest_checkpoint(const std::filesystem::path& dir, const RunIdentity& ours, std::ostream& warn);

}  // namespace usph::host
