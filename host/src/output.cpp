#include "output.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <fcntl.h>
#include <unistd.h>

#include "usph/state.hpp"

namespace fs = std::filesystem;

namespace usph::host {

namespace {
// fsync of an open file or folder; throws naming it.
void sync_path(const fs::path& p, int flags) {
  const int fd = ::open(p.c_str(), flags);
  const bool ok = fd >= 0 && ::fsync(fd) == 0;
  const int err = errno;
  if (fd >= 0) ::close(fd);
  if (!ok) throw std::runtime_error("cannot flush " + p.string() + " to disk: " + std::strerror(err));
}
}  // namespace

void write_file_atomically(const fs::path& path, const std::string& content, bool durable) {
  const fs::path tmp = path.parent_path() / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string() + ": " + std::strerror(errno));
    out.write(content.data(), std::streamsize(content.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("writing " + tmp.string() + " failed (disk full?)");
    }
  }
  std::error_code ec;
  if (durable) {
    try {
      sync_path(tmp, O_RDONLY);
    } catch (...) {
      fs::remove(tmp, ec);
      throw;
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
  }
  // The rename itself lives in the folder's entry: flushed too.
  if (durable) sync_path(path.parent_path().empty() ? fs::path(".") : path.parent_path(), O_RDONLY | O_DIRECTORY);
}

FrameWriter::FrameWriter(fs::path dir, bool vtk) : dir_(std::move(dir)), vtk_(vtk) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("cannot create output folder " + dir_.string() + ": " + ec.message());
}

std::string FrameWriter::stats_header(const core::Simulation& sim) {
  std::string h = "time,set,count,min_x,min_y,min_z,max_x,max_y,max_z,kinetic_energy,max_speed,mean_density_error,"
                  "max_density_error";
  for (int b = 0; b < sim.behavior_count(); ++b) h += std::string(",mean_weight.") + sim.behavior_id(b);
  return h + "\n";
}

int FrameWriter::remove_earlier_run() {
  static const std::regex own(R"((frame_\d{5}\.vtp|particles\.pvd|stats\.csv|run\.yaml|mesh_[A-Za-z0-9_-]+_\d{5}\.(obj|vdb)|checkpoint_\d{10}\.usph))"
                              R"(|\.(frame_\d{5}\.vtp|particles\.pvd|stats\.csv|run\.yaml|mesh_[A-Za-z0-9_-]+_\d{5}\.(obj|vdb)|checkpoint_\d{10}\.usph)\.tmp\d+)");
  int removed = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || !std::regex_match(name, own)) continue;
    if (fs::remove(e.path(), ec)) ++removed;
  }
  return removed;
}

int FrameWriter::tidy_for_resume(int last) {
  static const std::regex temporary(R"(\..+\.tmp\d+)");
  static const std::regex numbered(R"((frame|mesh_[A-Za-z0-9_-]+)_(\d{5,})\.(vtp|obj|vdb))");
  int removed = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    const std::string name = e.path().filename().string();
    std::smatch m;
    const bool stale = std::regex_match(name, temporary) ||
                       (std::regex_match(name, m, numbered) && std::stoll(m[2].str()) > last);
    if (e.is_regular_file() && stale && fs::remove(e.path(), ec)) ++removed;
  }
  return removed;
}

std::string FrameWriter::save_state() const {
  sdk::StateWriter w;
  w.put(uint64_t(frames_.size()));
  for (const auto& [t, name] : frames_) {
    w.put(t);
    w.put_string(name);
  }
  w.put_string(stats_);
  return w.take();
}

void FrameWriter::restore_state(const std::string& bytes) {
  sdk::StateReader r(bytes.data(), bytes.size());
  const uint64_t n = r.get<uint64_t>("the frame count");
  // Each entry takes at least 16 bytes: a larger count is damage, refused before anything is allocated.
  if (n > r.remaining() / 16) throw std::runtime_error("the checkpoint lists " + std::to_string(n) + " frames in " + std::to_string(r.remaining()) + " bytes");
  frames_.clear();
  for (uint64_t k = 0; k < n; ++k) {
    const double t = r.get<double>("a frame time");
    frames_.emplace_back(t, r.get_string("a frame name"));
  }
  stats_ = r.get_string("stats.csv");
  r.expect_end("the output state");
}

std::string FrameWriter::frame_name(int index) const {
  char buf[64];
  std::snprintf(buf, sizeof buf, "frame_%05d.vtp", index);
  return buf;
}

namespace {

struct Appended {
  std::string header;  // XML
  std::string data;    // raw bytes: per array a UInt64 byte count then the values
  template <class T>
  void add(const std::string& tag, const char* type, const std::string& name, int comps, const std::vector<T>& v) {
    header += "<" + tag + " type=\"" + type + "\" Name=\"" + name + "\" NumberOfComponents=\"" + std::to_string(comps) +
              "\" format=\"appended\" offset=\"" + std::to_string(data.size()) + "\"/>\n";
    const uint64_t bytes = uint64_t(v.size() * sizeof(T));
    data.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
    data.append(reinterpret_cast<const char*>(v.data()), bytes);
  }
};

// Component-major channel storage to VTK's interleaved tuples.
template <class T>
std::vector<T> interleave(const T* base, int64_t n, uint32_t comps) {
  std::vector<T> out(size_t(n) * comps);
  for (uint32_t c = 0; c < comps; ++c)
    for (int64_t i = 0; i < n; ++i) out[size_t(i) * comps + c] = base[c * n + i];
  return out;
}

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

}  // namespace

void FrameWriter::write_vtp(const core::Simulation& sim, const fs::path& file) const {
  const core::ParticleStore& ps = sim.particles();
  const int64_t n = ps.size();
  Appended point_data, points, verts;
  for (core::ChannelId k = 0; k < ps.channel_count(); ++k) {
    const core::Channel& ch = ps.channel(k);
    const core::ChannelSpec& s = ch.spec();
    if (!s.output || k == ps.position) continue;
    if (s.ragged) {
      std::vector<int32_t> counts(static_cast<size_t>(n));
      for (int64_t i = 0; i < n; ++i) counts[size_t(i)] = ch.offsets()[size_t(i) + 1] - ch.offsets()[size_t(i)];
      point_data.add("DataArray", "Int32", s.name + ".count", 1, counts);
      continue;
    }
    switch (s.type) {
      case core::ChannelType::real: point_data.add("DataArray", "Float64", s.name, int(s.components), interleave(ch.reals(), n, s.components)); break;
      case core::ChannelType::int32:
      case core::ChannelType::particle_index: point_data.add("DataArray", "Int32", s.name, int(s.components), interleave(ch.ints(), n, s.components)); break;
      case core::ChannelType::int64: point_data.add("DataArray", "Int64", s.name, int(s.components), interleave(ch.longs(), n, s.components)); break;
    }
  }
  // Offsets of the three sections into one appended block.
  std::string xml;
  xml += "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  xml += "<PolyData>\n<Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfVerts=\"" + std::to_string(n) +
         "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  std::string all = point_data.data;
  auto shifted = [&](Appended& a, size_t base) {
    // Re-base the offsets of a section written after others.
    std::string h = a.header, out;
    size_t pos = 0;
    while (true) {
      const size_t at = h.find("offset=\"", pos);
      if (at == std::string::npos) {
        out += h.substr(pos);
        break;
      }
      const size_t start = at + 8, stop = h.find('"', start);
      out += h.substr(pos, start - pos) + std::to_string(std::stoull(h.substr(start, stop - start)) + base);
      pos = stop;
    }
    return out;
  };
  points.add("DataArray", "Float64", "position", 3, interleave(ps.channel(ps.position).reals(), n, 3));
  std::vector<int64_t> conn(static_cast<size_t>(n)), offs(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) conn[size_t(i)] = i, offs[size_t(i)] = i + 1;
  verts.add("DataArray", "Int64", "connectivity", 1, conn);
  verts.add("DataArray", "Int64", "offsets", 1, offs);
  xml += "<PointData>\n" + point_data.header + "</PointData>\n";
  xml += "<Points>\n" + shifted(points, all.size()) + "</Points>\n";
  all += points.data;
  xml += "<Verts>\n" + shifted(verts, all.size()) + "</Verts>\n";
  all += verts.data;
  xml += "</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_";
  xml += all;
  xml += "\n</AppendedData>\n</VTKFile>\n";
  write_file_atomically(file, xml);
}

void FrameWriter::append_stats(const core::Simulation& sim) {
  const core::ParticleStore& ps = sim.particles();
  const int dims = sim.settings().dimensions;
  const int32_t n = ps.size();
  const int32_t* set_of = ps.sets();
  const double* m = ps.channel(ps.mass).reals();
  const double* rho = ps.channel(ps.density).reals();
  const double* rho0 = ps.channel(ps.rest_density).reals();
  struct Acc {
    int64_t count = 0, dens = 0;
    double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
    double hi[3] = {-std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), -std::numeric_limits<double>::max()};
    double ke = 0.0, vmax = 0.0, err_sum = 0.0, err_max = 0.0;
  };
  std::vector<Acc> acc(sim.sets().size());
  const int behaviors = sim.behavior_count();
  std::vector<double> weight_sum(acc.size() * size_t(behaviors), 0.0);
  for (int32_t i = 0; i < n; ++i) {
    Acc& a = acc[size_t(set_of[i])];
    ++a.count;
    for (int b = 0; b < behaviors; ++b) weight_sum[size_t(set_of[i]) * size_t(behaviors) + size_t(b)] += sim.weight_of(b, i);
    double v2 = 0.0;
    for (int k = 0; k < dims; ++k) {
      a.lo[k] = std::min(a.lo[k], ps.x(k)[i]);
      a.hi[k] = std::max(a.hi[k], ps.x(k)[i]);
      v2 += ps.v(k)[i] * ps.v(k)[i];
    }
    a.ke += 0.5 * m[i] * v2;
    a.vmax = std::max(a.vmax, std::sqrt(v2));
    if (std::isfinite(rho0[i]) && rho0[i] > 0.0 && rho[i] > 0.0) {
      const double e = std::max(0.0, rho[i] / rho0[i] - 1.0);
      ++a.dens;
      a.err_sum += e;
      a.err_max = std::max(a.err_max, e);
    }
  }
  std::ostringstream os;
  for (size_t s = 0; s < acc.size(); ++s) {
    const Acc& a = acc[s];
    os << num(sim.time()) << "," << sim.sets()[s].name << "," << a.count;
    for (int k = 0; k < 3; ++k) os << "," << (k < dims && a.count ? num(a.lo[k]) : "");
    for (int k = 0; k < 3; ++k) os << "," << (k < dims && a.count ? num(a.hi[k]) : "");
    os << "," << num(a.ke) << "," << num(a.vmax) << ",";
    if (a.dens) os << num(a.err_sum / double(a.dens)) << "," << num(a.err_max);
    else os << ",";
    for (int b = 0; b < behaviors; ++b)
      os << "," << (a.count ? num(weight_sum[s * size_t(behaviors) + size_t(b)] / double(a.count)) : "");
    os << "\n";
  }
  if (stats_.empty()) stats_ = stats_header(sim);
  stats_ += os.str();
  write_file_atomically(dir_ / "stats.csv", stats_);
}

void FrameWriter::write(const core::Simulation& sim, int index) {
  if (vtk_) {
    const std::string name = frame_name(index);
    write_vtp(sim, dir_ / name);
    frames_.emplace_back(sim.time(), name);
    std::ostringstream pvd;
    pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
    for (const auto& [t, f] : frames_)
      pvd << "<DataSet timestep=\"" << std::setprecision(12) << t << "\" group=\"\" part=\"0\" file=\"" << f << "\"/>\n";
    pvd << "</Collection>\n</VTKFile>\n";
    write_file_atomically(series_file(), pvd.str());
  }
  append_stats(sim);
}

}  // namespace usph::host
