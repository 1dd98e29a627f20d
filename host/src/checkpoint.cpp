// Checkpoints: writing, finding and reading them back (format in checkpoint.hpp).
#include "checkpoint.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "plugin_loader.hpp"
#include "usph/state.hpp"

namespace fs = std::filesystem;

namespace usph::host {

namespace {

constexpr char magic[8] = {'U', 'S', 'P', 'H', 'C', 'K', 'P', 'T'};
constexpr uint32_t format_version = 1;
constexpr size_t header_bytes = 28;

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

uint64_t fnv1a(const void* data, size_t size, uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

uint64_t file_hash(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file.string() + " to hash it: " + std::strerror(errno));
  uint64_t h = 1469598103934665603ull;
  std::vector<char> buf(1 << 20);
  while (in) {
    in.read(buf.data(), std::streamsize(buf.size()));
    h = fnv1a(buf.data(), size_t(in.gcount()), h);
  }
  return h;
}

std::string hex(uint64_t v) {
  std::ostringstream os;
  os << std::hex << std::setw(16) << std::setfill('0') << v;
  return os.str();
}

void put_identity(sdk::StateWriter& w, const RunIdentity& id) {
  w.put_string(id.scene_file);
  w.put(id.scene_hash);
  w.put(id.end);
  w.put(id.fps);
  w.put(id.build_hash);
  w.put(uint64_t(id.plugins.size()));
  for (const auto& p : id.plugins) {
    w.put_string(p.id);
    w.put_string(p.version);
    w.put_string(p.file);
    w.put(p.hash);
  }
}

RunIdentity get_identity(sdk::StateReader& r) {
  RunIdentity id;
  id.scene_file = r.get_string("the scene file");
  id.scene_hash = r.get<uint64_t>("the scene hash");
  id.end = r.get<double>("the end time");
  id.fps = r.get<double>("the frame rate");
  id.build_hash = r.get<uint64_t>("the build hash");
  const uint64_t n = r.get<uint64_t>("the plugin count");
  // Each entry takes at least 32 bytes: a larger count is damage, refused before anything is allocated.
  if (n > r.remaining() / 32) throw std::runtime_error("it lists " + std::to_string(n) + " plugins in " + std::to_string(r.remaining()) + " bytes");
  for (uint64_t k = 0; k < n; ++k) {
    RunIdentity::Plugin p;
    p.id = r.get_string("a plugin id");
    p.version = r.get_string("a plugin version");
    p.file = r.get_string("a plugin file");
    p.hash = r.get<uint64_t>("a plugin hash");
    id.plugins.push_back(std::move(p));
  }
  return id;
}

std::string number(double v) {
  std::ostringstream os;
  os << std::setprecision(12) << v;
  return os.str();
}

}  // namespace

RunIdentity identity_of(const SceneSpec& scene) {
  RunIdentity id;
  std::error_code ec;
  const fs::path abs = fs::weakly_canonical(scene.file, ec);
  id.scene_file = (ec ? scene.file : abs).string();
  id.scene_hash = file_hash(scene.file);
  id.end = scene.end;
  id.fps = scene.fps;
  id.build_hash = file_hash("/proc/self/exe");
  for (const auto& b : scene.behaviors) {
    const std::string file = b.loaded->file.string();
    const bool seen = std::any_of(id.plugins.begin(), id.plugins.end(), [&](const auto& p) { return p.id == b.loaded->desc.id; });
    if (!seen) id.plugins.push_back({b.loaded->desc.id, b.loaded->desc.version, file, file_hash(b.loaded->file)});
  }
  return id;
}

std::string identity_differences(const RunIdentity& saved, const RunIdentity& ours) {
  std::vector<std::string> d;
  if (saved.scene_hash != ours.scene_hash)
    d.push_back("it was written for scene " + saved.scene_file + " (hash " + hex(saved.scene_hash) + "), this is " +
                ours.scene_file + " (hash " + hex(ours.scene_hash) + ")" +
                (saved.scene_file == ours.scene_file ? ": the file changed since" : ""));
  if (saved.end != ours.end) d.push_back("its run ends at " + number(saved.end) + " s, this one at " + number(ours.end) + " s");
  if (saved.fps != ours.fps) d.push_back("its fps is " + number(saved.fps) + ", this run's " + number(ours.fps));
  if (saved.build_hash != ours.build_hash)
    d.push_back("it was written by another build of usph (executable hash " + hex(saved.build_hash) + ", this one " +
                hex(ours.build_hash) + ")");
  for (const auto& p : saved.plugins) {
    const auto it = std::find_if(ours.plugins.begin(), ours.plugins.end(), [&](const auto& q) { return q.id == p.id; });
    if (it == ours.plugins.end()) d.push_back("it used behavior '" + p.id + "', which this run does not load");
    else if (it->version != p.version || it->hash != p.hash)
      d.push_back("behavior '" + p.id + "' was " + p.version + " from " + p.file + " (hash " + hex(p.hash) + "), now " +
                  it->version + " from " + it->file + " (hash " + hex(it->hash) + ")");
  }
  for (const auto& q : ours.plugins)
    if (std::none_of(saved.plugins.begin(), saved.plugins.end(), [&](const auto& p) { return p.id == q.id; }))
      d.push_back("this run loads behavior '" + q.id + "', which the checkpoint's did not");
  std::string out;
  for (const auto& s : d) out += (out.empty() ? "" : "; ") + s;
  return out;
}

Checkpointer::Checkpointer(const SceneSpec& scene, fs::path dir, RunIdentity identity)
    : spec_(scene.checkpoint), dir_(std::move(dir)), identity_(std::move(identity)), last_wall_(wall_now()),
      keep_(scene.checkpoint.enabled ? scene.checkpoint.keep : 2) {}

bool Checkpointer::due_after_frame(int64_t frame) const {
  return spec_.enabled && spec_.every_frames > 0 && frame % spec_.every_frames == 0;
}

bool Checkpointer::due_by_clock() const {
  return spec_.enabled && spec_.every_seconds > 0.0 && wall_now() - last_wall_ >= spec_.every_seconds;
}

fs::path Checkpointer::write(const core::Simulation& sim, const FrameWriter& writer, int64_t frame) {
  sdk::StateWriter body;
  put_identity(body, identity_);
  body.put(frame);
  body.put(sim.time());
  body.put(sim.steps());
  body.put_string(writer.save_state());
  body.put_string(sim.save_state());
  const std::string& b = body.bytes();
  std::string file(magic, sizeof magic);
  sdk::StateWriter head;
  head.put(format_version);
  head.put(uint64_t(b.size()));
  head.put(fnv1a(b.data(), b.size()));
  file += head.bytes();
  file += b;
  char name[64];
  std::snprintf(name, sizeof name, "checkpoint_%010lld.usph", (long long)sim.steps());
  const fs::path path = dir_ / name;
  write_file_atomically(path, file, true);
  last_wall_ = wall_now();
  const auto files = checkpoint_files(dir_);
  std::error_code ec;
  for (size_t k = size_t(keep_); k < files.size(); ++k) fs::remove(files[k], ec);
  return path;
}

std::vector<fs::path> checkpoint_files(const fs::path& dir) {
  static const std::regex name(R"(checkpoint_\d{10}\.usph)");
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && std::regex_match(e.path().filename().string(), name)) out.push_back(e.path());
  // Zero-padded step counts: the newest has the greatest name.
  std::sort(out.begin(), out.end(), [](const fs::path& a, const fs::path& b) { return a.filename() > b.filename(); });
  return out;
}

Checkpoint read_checkpoint(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open: " + std::strerror(errno));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto bad = [&](const std::string& why) { return std::runtime_error(file.string() + ": " + why); };
  if (bytes.size() < header_bytes || std::memcmp(bytes.data(), magic, sizeof magic) != 0)
    throw bad("not a usph checkpoint (no USPHCKPT header)");
  sdk::StateReader head(bytes.data() + sizeof magic, header_bytes - sizeof magic);
  const uint32_t version = head.get<uint32_t>();
  if (version != format_version)
    throw bad("checkpoint format " + std::to_string(version) + ", this usph reads format " + std::to_string(format_version));
  const uint64_t length = head.get<uint64_t>(), hash = head.get<uint64_t>();
  if (length != bytes.size() - header_bytes)
    throw bad("truncated or padded: the header gives " + std::to_string(length) + " bytes of body, the file has " +
              std::to_string(bytes.size() - header_bytes));
  if (fnv1a(bytes.data() + header_bytes, size_t(length)) != hash) throw bad("damaged: the body's hash does not match its header");
  Checkpoint c;
  c.file = file;
  try {
    sdk::StateReader r(bytes.data() + header_bytes, length);
    c.identity = get_identity(r);
    c.frame = r.get<int64_t>("the frame");
    c.time = r.get<double>("the time");
    c.steps = r.get<int64_t>("the steps");
    c.output_state = r.get_string("the output state");
    c.simulation_state = r.get_string("the simulation state");
    r.expect_end("the checkpoint");
  } catch (const std::runtime_error& e) {
    throw bad(std::string("unreadable body: ") + e.what());
  }
  return c;
}

Checkpoint load_newest_checkpoint(const fs::path& dir, const RunIdentity& ours, std::ostream& warn) {
  const auto files = checkpoint_files(dir);
  if (files.empty())
    throw std::runtime_error("no checkpoint to resume from in " + dir.string() +
                             " (checkpoint_NNNNNNNNNN.usph, written by output.checkpoint or when a run is interrupted)");
  for (const auto& f : files) {
    Checkpoint c;
    try {
      c = read_checkpoint(f);
    } catch (const std::runtime_error& e) {
      warn << "usph: warning: skipping " << e.what() << "\n";
      continue;
    }
    if (const std::string d = identity_differences(c.identity, ours); !d.empty())
      throw std::runtime_error("cannot resume from " + f.string() + ": " + d +
                               ". Resume with the scene and build that wrote it, or start the run again without --resume");
    return c;
  }
  throw std::runtime_error("no checkpoint in " + dir.string() + " reads back whole (" + std::to_string(files.size()) +
                           " damaged ones skipped, see above)");
}

}  // namespace usph::host
