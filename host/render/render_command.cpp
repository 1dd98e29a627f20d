#include "render_command.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "frame_reader.hpp"
#include "run_info.hpp"
#include "splat_renderer.hpp"

namespace fs = std::filesystem;

namespace usph::render {

fs::path find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::stringstream ss(path);
  for (std::string dir; std::getline(ss, dir, ':');) {
    const fs::path p = fs::path(dir.empty() ? "." : dir) / name;
    if (::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p)) return p;
  }
  return {};
}

namespace {

std::string label_of(const std::string& colour) {
  if (colour == "velocity") return "speed m/s";
  if (colour == "density") return "density kg/m^3";
  if (colour == "temperature") return "temperature K";
  if (colour.rfind("weight:", 0) == 0) return "weight " + colour.substr(7);
  return colour;
}

std::string available(const Frame& f) {
  std::string s = "velocity";
  for (const auto& [name, a] : f.arrays) {
    if (a.components != 1) continue;
    s += ", " + (name.rfind("weight.", 0) == 0 ? "weight:" + name.substr(7) : name);
  }
  return s;
}

// Bounds of the particles of f for which keep(i) holds.
template <class Keep>
Bounds bounds_of(const Frame& f, Keep&& keep) {
  Bounds b;
  for (int64_t i = 0; i < f.count; ++i)
    if (keep(i))
      for (size_t a = 0; a < 3; ++a) {
        b.lo[a] = std::min(b.lo[a], f.position[size_t(i) * 3 + a]);
        b.hi[a] = std::max(b.hi[a], f.position[size_t(i) * 3 + a]);
      }
  return b;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

int run_render(const RenderOptions& o, std::ostream& out, std::ostream& err) {
  const host::RunInfo info = host::read_run_info(o.run_dir);
  const auto series = read_series(o.run_dir);
  // A negative frame counts from the end (-1: the last).
  std::optional<int> frame = o.frame;
  if (frame && *frame < 0) frame = int(series.size()) + *frame;
  if (frame && (*frame < 0 || size_t(*frame) >= series.size())) {
    err << "usph: error: --frame " << *o.frame << " is not in the run: it has frames 0 to " << series.size() - 1
        << " (or -1 to -" << series.size() << " from the end)\n";
    return 1;
  }
  if (o.width < 64 || o.height < 64 || o.width > 8192 || o.height > 8192) {
    err << "usph: error: --size " << o.width << "x" << o.height << " is out of range: 64 to 8192 pixels a side\n";
    return 1;
  }
  const fs::path out_dir = o.out_dir.empty() ? o.run_dir / "render" : o.out_dir;
  fs::create_directories(out_dir);
  // Drawing every frame replaces an earlier rendering: its pictures past this run's last frame must not linger.
  if (!frame) {
    const std::regex own(R"(render_\d{5}\.png|movie\.mp4)");
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out_dir, ec))
      if (e.is_regular_file() && std::regex_match(e.path().filename().string(), own)) fs::remove(e.path(), ec);
  }
  std::vector<size_t> todo;
  for (size_t k = 0; k < series.size(); ++k)
    if (!frame || size_t(*frame) == k) todo.push_back(k);

  std::vector<uint8_t> is_boundary, hidden(info.sets.size(), 0);
  for (const auto& s : info.sets) is_boundary.push_back(s.boundary ? 1 : 0);
  for (const std::string& name : o.hide) {
    std::string names;
    bool found = false;
    for (size_t k = 0; k < info.sets.size(); ++k) {
      names += (k ? ", " : "") + info.sets[k].name;
      if (info.sets[k].name == name) hidden[k] = 1, found = true;
    }
    if (!found) throw std::runtime_error("--hide " + name + ": the run has no set of that name (its sets: " + names + ")");
  }
  // auto: 2D draws every wall; 3D draws the walls the camera sees from inside (a cutaway).
  const bool show_boundary = o.boundary != "hide";
  const bool cutaway = o.boundary == "auto" && info.dimensions == 3;
  auto drawn = [&](const Frame& f, int64_t i) {
    const FrameArray* set = f.find("set_index");
    const int s = set ? int(set->values[size_t(i)]) : 0;
    return !(s >= 0 && size_t(s) < is_boundary.size() && (is_boundary[size_t(s)] || hidden[size_t(s)]));
  };
  // The colour quantity of frame k; a frame without it ends the command with the arrays it has.
  auto values_of = [&](const Frame& f, size_t k) {
    auto v = colour_values(f, o.colour);
    if (!v)
      throw std::runtime_error("frame " + series[k].file.filename().string() + " has no '" + o.colour +
                               "' to colour by (it has " + available(f) + ")");
    return std::move(*v);
  };

  // The view frames the first frame's particles (boundaries included, so the tank stays put).
  const Frame first = read_frame(series.front().file);
  Bounds b = bounds_of(first, [](int64_t) { return true; });
  if (first.count == 0) b.lo = b.hi = {0, 0, 0};
  const FrameArray* first_sets = first.find("set_index");
  const Bounds walls = bounds_of(first, [&](int64_t i) {
    const int s = first_sets ? int(first_sets->values[size_t(i)]) : 0;
    return s >= 0 && size_t(s) < is_boundary.size() && is_boundary[size_t(s)];
  });
  const int pw = plot_width(o.width);
  const Camera cam = info.camera.given
                         ? scene_camera(info.camera.projection == "orthographic", info.camera.position, info.camera.target,
                                        info.camera.up, info.camera.fov, info.camera.height, pw, o.height)
                         : fit_camera(info.dimensions, b, pw, o.height, info.up);

  // The colour range: given, [0, 1] for weights, else the drawn frames' range of the non-boundary particles.
  double lo = 0.0, hi = 1.0;
  if (o.range) {
    lo = o.range->first, hi = o.range->second;
  } else if (o.colour.rfind("weight:", 0) != 0) {
    lo = o.colour == "velocity" ? 0.0 : 1e300, hi = -1e300;
    for (size_t k : todo) {
      const Frame f = k == 0 ? first : read_frame(series[k].file);
      const std::vector<double> v = values_of(f, k);
      for (int64_t i = 0; i < f.count; ++i)
        if (drawn(f, i) && std::isfinite(v[size_t(i)])) lo = std::min(lo, v[size_t(i)]), hi = std::max(hi, v[size_t(i)]);
    }
    if (lo > hi) lo = 0.0, hi = 1.0;  // nothing drawn but walls
    if (!(hi > lo)) hi = lo + 1.0;
  }

  SplatOptions so;
  so.width = o.width, so.height = o.height, so.radius = o.radius, so.spacing = info.spacing;
  so.dimensions = info.dimensions, so.show_boundary = show_boundary, so.set_is_boundary = is_boundary;
  so.cutaway = cutaway, so.walls = walls, so.set_hidden = hidden;
  so.quantity_label = label_of(o.colour), so.lo = lo, so.hi = hi;
  for (size_t k : todo) {
    const Frame f = k == 0 ? first : read_frame(series[k].file);
    const std::vector<double> v = values_of(f, k);
    so.time = series[k].time;
    char name[32];
    std::snprintf(name, sizeof name, "render_%05zu.png", k);
    write_png(splat(f, v, cam, so), out_dir / name);
    if (!o.quiet && (todo.size() < 20 || k % 10 == 0 || k + 1 == series.size()))
      out << "usph: rendered " << (out_dir / name).string() << " (t = " << series[k].time << " s)\n";
  }
  if (!o.quiet) out << "usph: " << todo.size() << " frames in " << out_dir.string() << ", colour " << o.colour << " in [" << lo << ", " << hi << "]\n";
  if (!o.movie) return 0;
  const fs::path ffmpeg = find_on_path("ffmpeg");
  if (ffmpeg.empty()) {
    err << "usph: error: --movie needs ffmpeg, which is not on PATH: install the Debian package (apt-get install "
           "ffmpeg) and run again; the PNG frames are in " << out_dir.string() << "\n";
    return 1;
  }
  const fs::path movie = out_dir / "movie.mp4", tmp = out_dir / (".movie.tmp" + std::to_string(::getpid()) + ".mp4");
  char fps[32];
  std::snprintf(fps, sizeof fps, "%.6g", info.fps);
  const std::string cmd = shell_quote(ffmpeg.string()) + " -y -loglevel error -framerate " + fps + " -start_number " +
                          std::to_string(todo.front()) + " -i " + shell_quote((out_dir / "render_%05d.png").string()) +
                          " -frames:v " + std::to_string(todo.size()) +
                          " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p " + shell_quote(tmp.string());
  const int st = std::system(cmd.c_str());
  if (st != 0) {
    std::error_code ec;
    fs::remove(tmp, ec);
    err << "usph: error: ffmpeg failed (exit status " << (WIFEXITED(st) ? WEXITSTATUS(st) : -1) << "): " << cmd << "\n";
    return 1;
  }
  fs::rename(tmp, movie);
  if (!o.quiet) out << "usph: movie " << movie.string() << "\n";
  return 0;
}

}  // namespace usph::render
