#include "frame_reader.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace usph::render {

const FrameArray* Frame::find(const std::string& name) const {
  auto it = arrays.find(name);
  return it == arrays.end() ? nullptr : &it->second;
}

namespace {

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + file.string() + ": " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const size_t at = tag.find(key);
  if (at == std::string::npos) return "";
  const size_t start = at + key.size(), stop = tag.find('"', start);
  return stop == std::string::npos ? "" : tag.substr(start, stop - start);
}

template <class T>
void convert(const char* bytes, size_t count, std::vector<double>& out) {
  out.resize(count);
  for (size_t i = 0; i < count; ++i) {
    T v;
    std::memcpy(&v, bytes + i * sizeof(T), sizeof(T));
    out[i] = double(v);
  }
}

}  // namespace

// The frame in `text` (the bytes of `file`, named in errors).
static Frame parse_frame(const fs::path& file, const std::string& text) {
  auto fail = [&](const std::string& why) -> void { throw std::runtime_error(file.string() + ": " + why); };
  const std::string marker = "<AppendedData encoding=\"raw\">\n_";
  const size_t data_at = text.find(marker);
  if (data_at == std::string::npos) fail("not a usph frame (no raw appended data)");
  const std::string header = text.substr(0, data_at);
  const size_t base = data_at + marker.size();
  Frame f;
  {
    const std::regex points(R"re(NumberOfPoints="(\d+)")re");
    std::smatch m;
    if (!std::regex_search(header, m, points)) fail("no NumberOfPoints");
    f.count = std::stoll(m[1]);
    // Each particle takes at least 8 bytes of positions: a larger count is a corrupt header.
    if (uint64_t(f.count) > text.size() / 8) fail("NumberOfPoints " + m[1].str() + " is more than the file holds");
  }
  const size_t points_at = header.find("<Points>");
  size_t pos = 0;
  while ((pos = header.find("<DataArray ", pos)) != std::string::npos) {
    const size_t end = header.find('>', pos);
    if (end == std::string::npos) fail("unterminated DataArray tag");
    const std::string tag = header.substr(pos, end - pos);
    const bool is_points = points_at != std::string::npos && pos > points_at && pos < header.find("</Points>");
    pos = end;
    const std::string name = attribute(tag, "Name"), type = attribute(tag, "type"), off = attribute(tag, "offset");
    if (name == "connectivity" || name == "offsets") continue;
    const int comps = std::max(1, std::atoi(attribute(tag, "NumberOfComponents").c_str()));
    if (off.empty()) fail("DataArray '" + name + "' without an offset");
    const uint64_t offset = std::stoull(off);
    if (base + offset + 8 > text.size()) fail("DataArray '" + name + "' lies past the end of the file (truncated?)");
    uint64_t bytes = 0;
    std::memcpy(&bytes, text.data() + base + offset, 8);
    const size_t size = type == "Float64" || type == "Int64" ? 8 : type == "Int32" || type == "Float32" ? 4 : 0;
    if (size == 0) fail("DataArray '" + name + "' has unsupported type '" + type + "'");
    if (bytes != uint64_t(f.count) * uint64_t(comps) * size || base + offset + 8 + bytes > text.size())
      fail("DataArray '" + name + "' holds " + std::to_string(bytes) + " bytes, not " + std::to_string(f.count) +
           " x " + std::to_string(comps) + " values (truncated?)");
    FrameArray a;
    a.components = comps;
    const char* p = text.data() + base + offset + 8;
    const size_t count = size_t(f.count) * size_t(comps);
    if (type == "Float64") convert<double>(p, count, a.values);
    else if (type == "Float32") convert<float>(p, count, a.values);
    else if (type == "Int64") convert<int64_t>(p, count, a.values);
    else convert<int32_t>(p, count, a.values);
    if (is_points) {
      if (comps != 3) fail("points must have 3 components");
      f.position = std::move(a.values);
    } else {
      f.arrays[name] = std::move(a);
    }
  }
  if (f.position.size() != size_t(f.count) * 3) fail("no point positions");
  return f;
}

Frame read_frame(const fs::path& file) {
  try {
    return parse_frame(file, slurp(file));
  } catch (const std::logic_error& e) {  // a number that does not parse (std::stoll and friends)
    throw std::runtime_error(file.string() + ": malformed frame header (" + e.what() + ")");
  }
}

std::vector<SeriesEntry> read_series(const fs::path& dir) {
  const fs::path pvd = dir / "particles.pvd";
  if (!fs::exists(pvd))
    throw std::runtime_error(pvd.string() + " not found: the run wrote no frames (output format none?) or " +
                             dir.string() + " is not a run folder");
  const std::string text = slurp(pvd);
  std::vector<SeriesEntry> out;
  const std::regex entry(R"re(<DataSet timestep="([^"]+)"[^>]* file="([^"]+)")re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), entry); it != std::sregex_iterator(); ++it)
    out.push_back({std::stod((*it)[1]), dir / (*it)[2].str()});
  if (out.empty()) throw std::runtime_error(pvd.string() + " lists no frames");
  return out;
}

}  // namespace usph::render
