// Reads back usph's own frames (frame_NNNNN.vtp: VTK XML PolyData, raw appended binary with UInt64 headers, as
// host/src/output.cpp writes them) and the particles.pvd series, checking every length before use.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace usph::render {

struct FrameArray {
  int components = 1;
  std::vector<double> values;  // interleaved tuples, converted to double whatever the stored type
};

struct Frame {
  int64_t count = 0;
  std::vector<double> position;            // 3 per particle
  std::map<std::string, FrameArray> arrays;  // point data by name (velocity, density, set_index, weight.fluid, ...)
  // The named array, or nullptr.
  const FrameArray* find(const std::string& name) const;
};

// Throws std::runtime_error naming the file and what is malformed.
Frame read_frame(const std::filesystem::path& file);

struct SeriesEntry {
  double time = 0.0;
  std::filesystem::path file;
};
// The frames of DIR/particles.pvd in order; throws when the file is missing or lists nothing.
std::vector<SeriesEntry> read_series(const std::filesystem::path& dir);

}  // namespace usph::render
