#include "plugin_loader.hpp"

#include "elf_check.hpp"
#include "usph/core/particle_store.hpp"

// Boost 1.74's library_info.hpp uses std::vector and std::string without including them.
#include <string>
#include <vector>
#ifndef BOOST_DLL_USE_STD_FS
#define BOOST_DLL_USE_STD_FS
#endif
#include <boost/dll/library_info.hpp>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace usph::host {

const char* to_string(LoadStatus s) {
  switch (s) {
    case LoadStatus::ok: return "ok";
    case LoadStatus::not_a_plugin: return "not a plugin";
    case LoadStatus::missing_entry: return "missing entry";
    case LoadStatus::load_failed: return "load failed";
    case LoadStatus::abi_major_mismatch: return "ABI major mismatch";
    case LoadStatus::abi_minor_newer: return "newer ABI minor";
    case LoadStatus::struct_oversized: return "oversized struct";
    case LoadStatus::invalid_descriptor: return "invalid descriptor";
    case LoadStatus::duplicate_id: return "duplicate id";
    case LoadStatus::init_failed: return "init failed";
  }
  return "?";
}

struct PluginLoader::Library {
  fs::path file;
  boost::dll::shared_library handle;
  std::string name, version;
};

namespace {

std::string host_version() { return std::to_string(USPH_ABI_MAJOR) + "." + std::to_string(USPH_ABI_MINOR); }

bool is_identifier(const char* s) {
  if (!s || !*s || !(std::isalpha(static_cast<unsigned char>(*s)) || *s == '_')) return false;
  for (; *s; ++s)
    if (!(std::isalnum(static_cast<unsigned char>(*s)) || *s == '_')) return false;
  return true;
}

bool is_snake_case(const char* s) {
  if (!s || !*s || !std::islower(static_cast<unsigned char>(*s))) return false;
  for (; *s; ++s)
    if (!(std::islower(static_cast<unsigned char>(*s)) || std::isdigit(static_cast<unsigned char>(*s)) || *s == '_'))
      return false;
  return true;
}

void loader_report(void*, int32_t level, const char* message) {
  std::cerr << "usph: plugin " << (level >= USPH_LOG_ERROR ? "error" : level == USPH_LOG_WARNING ? "warning" : "info")
            << ": " << (message ? message : "") << "\n";
}

usph_status no_context(void*, uint32_t, const int32_t*) { return USPH_ERROR; }
usph_status no_pass(void*, uint32_t) { return USPH_ERROR; }
usph_status no_reduce(void*, const usph_real*, int32_t, usph_real*) { return USPH_ERROR; }

// Copies an array of plugin structs into host-sized, zero-filled ones. The array stride is the plugin's
// struct_size (read from the first element), which may be smaller than ours (older minor) but never larger.
template <class T>
bool copy_table(const T* src, uint32_t count, std::vector<T>& out, const char* what, std::string& error,
                LoadStatus& status) {
  out.assign(count, T{});
  if (count == 0) return true;
  if (!src) {
    error = std::string(what) + " table is NULL but its count is " + std::to_string(count);
    status = LoadStatus::invalid_descriptor;
    return false;
  }
  const uint32_t stride = src->struct_size;
  if (stride > sizeof(T)) {
    error = std::string(what) + " entries are " + std::to_string(stride) + " bytes, larger than this host's " +
            std::to_string(sizeof(T)) + " for ABI " + host_version();
    status = LoadStatus::struct_oversized;
    return false;
  }
  if (stride < 2 * sizeof(uint32_t)) {
    error = std::string(what) + " entries have struct_size " + std::to_string(stride) + " (too small)";
    status = LoadStatus::invalid_descriptor;
    return false;
  }
  const auto* bytes = reinterpret_cast<const unsigned char*>(src);
  for (uint32_t i = 0; i < count; ++i) {
    const auto* e = reinterpret_cast<const T*>(bytes + size_t(i) * stride);
    if (e->struct_size != stride) {
      error = std::string(what) + " entry " + std::to_string(i) + " has struct_size " + std::to_string(e->struct_size) +
              ", entry 0 has " + std::to_string(stride);
      status = LoadStatus::invalid_descriptor;
      return false;
    }
    std::memcpy(&out[i], e, stride);
    out[i].struct_size = sizeof(T);
  }
  return true;
}

// Channel flags: a plugin built before ABI 1.7 could not mean USPH_CHANNEL_ON_REQUEST, so that bit is cleared;
// from 1.7 on, unknown bits are refused, and a channel on request needs the callback that requests it.
LoadResult check_channel_flags(const usph_behavior_desc& d, uint16_t minor, std::vector<usph_channel_desc>& channels,
                               const std::string& where) {
  constexpr uint32_t known = USPH_CHANNEL_PERSISTENT | USPH_CHANNEL_RAGGED | USPH_CHANNEL_NO_OUTPUT | USPH_CHANNEL_ON_REQUEST;
  for (size_t k = 0; k < channels.size(); ++k) {
    usph_channel_desc& c = channels[k];
    if (minor < 7) {
      c.flags &= ~USPH_CHANNEL_ON_REQUEST;
      continue;
    }
    const std::string name = std::string("channel '") + c.name + "'";
    if (c.flags & ~known)
      return {LoadStatus::invalid_descriptor,
              where + name + " has unknown flags " + std::to_string(c.flags & ~known) + " (ABI " + host_version() +
                  " knows USPH_CHANNEL_PERSISTENT = 1, USPH_CHANNEL_RAGGED = 2, USPH_CHANNEL_NO_OUTPUT = 4, "
                  "USPH_CHANNEL_ON_REQUEST = 8)"};
    if (!(c.flags & USPH_CHANNEL_ON_REQUEST)) continue;
    if (!d.channel_requests)
      return {LoadStatus::invalid_descriptor,
              where + name + " is USPH_CHANNEL_ON_REQUEST but channel_requests is NULL: set it "
                      "(usph::sdk::channel_requests<&fn>) or drop the flag"};
    if (k >= 64)
      return {LoadStatus::invalid_descriptor, where + name + " is USPH_CHANNEL_ON_REQUEST at entry " +
                                                  std::to_string(k) + " of the table; only the first 64 can be requested"};
  }
  return {};
}

// Checks struct_size and version of a top-level descriptor (library or behavior).
LoadResult check_header(uint32_t struct_size, uint16_t major, uint16_t minor, size_t host_size, const std::string& what,
                        const std::string& file) {
  const std::string built = std::to_string(major) + "." + std::to_string(minor);
  if (major != USPH_ABI_MAJOR)
    return {LoadStatus::abi_major_mismatch,
            file + ": " + what + " was built against usph ABI " + built + ", but this host speaks ABI " + host_version() +
                ": rebuild the plugin against usph SDK " + std::to_string(USPH_ABI_MAJOR) + ".x"};
  if (minor > USPH_ABI_MINOR)
    return {LoadStatus::abi_minor_newer,
            file + ": " + what + " was built against usph ABI " + built + ", newer than this host's ABI " +
                host_version() + ": upgrade usph, or rebuild the plugin against SDK " + host_version()};
  if (struct_size > host_size)
    return {LoadStatus::struct_oversized,
            file + ": " + what + " descriptor is " + std::to_string(struct_size) + " bytes, larger than the " +
                std::to_string(host_size) + " bytes of ABI " + host_version() + " (which it claims, built " + built +
                "): the plugin is corrupt or was built against a modified SDK; rebuild it against SDK " +
                host_version()};
  if (struct_size < 2 * sizeof(uint32_t))
    return {LoadStatus::invalid_descriptor, file + ": " + what + " descriptor has struct_size " +
                                                std::to_string(struct_size) + ", too small to be valid"};
  return {};
}

}  // namespace

std::string closest_name(const std::string& name, const std::vector<std::string>& options) {
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (size_t j = 1; j <= b.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::string best;
  size_t best_d = std::max<size_t>(2, name.size() / 3) + 1;
  for (const auto& o : options) {
    const size_t d = distance(name, o);
    if (d < best_d) best_d = d, best = o;
  }
  return best;
}

const usph_host_api* PluginLoader::loader_host_api() {
  static const usph_host_api api = {sizeof(usph_host_api), USPH_ABI_MAJOR, USPH_ABI_MINOR, &loader_report,
                                    &no_context, &no_pass, &no_reduce};
  return &api;
}

PluginLoader::PluginLoader() = default;
PluginLoader::~PluginLoader() {
  // Descriptors before libraries.
  behaviors_.clear();
  libraries_.clear();
}

std::vector<fs::path> PluginLoader::default_search_path() {
  std::vector<fs::path> out;
  std::error_code ec;
  const fs::path exe = boost::dll::program_location(ec);
  if (!ec) out.push_back(exe.parent_path().parent_path() / USPH_PLUGIN_SUBDIR);
  if (const char* env = std::getenv("USPH_PLUGIN_PATH")) {
    std::stringstream ss(env);
    std::string dir;
    while (std::getline(ss, dir, ':'))
      if (!dir.empty()) out.emplace_back(dir);
  }
  return out;
}

void PluginLoader::add_search_dir(const fs::path& dir) {
  if (std::find(search_.begin(), search_.end(), dir) == search_.end()) search_.push_back(dir);
}

LoadResult PluginLoader::screen(const fs::path& file, Candidate& out) {
  out.file = file;
  out.advertised_ids.clear();
  std::vector<std::string> symbols;
  // boost::dll trusts the section table; a damaged one is refused here first.
  if (const std::string problem = elf_problem(file); !problem.empty())
    return {LoadStatus::not_a_plugin, file.string() + ": not a shared library (" + problem + ")"};
  try {
    boost::dll::library_info info(file, false);
    symbols = info.symbols(USPH_PLUGIN_SECTION_NAME);
  } catch (const std::exception&) {
    // An empty, truncated or non-ELF file makes library_info throw (std::ios_base::failure among others).
    return {LoadStatus::not_a_plugin, file.string() + ": not a shared library (not ELF, empty or truncated)"};
  }
  if (symbols.empty())
    return {LoadStatus::not_a_plugin, file.string() + ": not a usph plugin (no " USPH_PLUGIN_SECTION_NAME
                                                      " section); build it with usph_add_behavior() and "
                                                      "USPH_PLUGIN_ENTRY()"};
  bool entry = false;
  const std::string prefix = USPH_BEHAVIOR_SYMBOL_PREFIX;
  for (const auto& s : symbols) {
    if (s == USPH_ENTRY_SYMBOL) entry = true;
    if (s.rfind(prefix, 0) == 0) out.advertised_ids.push_back(s.substr(prefix.size()));
  }
  std::sort(out.advertised_ids.begin(), out.advertised_ids.end());
  if (!entry)
    return {LoadStatus::missing_entry, file.string() + ": has a " USPH_PLUGIN_SECTION_NAME
                                                       " section but no '" USPH_ENTRY_SYMBOL
                                                       "' entry; add USPH_PLUGIN_ENTRY(your_entry_function)"};
  return {};
}

std::vector<Candidate> PluginLoader::discover(std::vector<std::string>* skipped) const {
  std::vector<Candidate> out;
  for (const auto& dir : search_) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string name = e.path().filename().string();
      if (e.is_regular_file(ec) && (name.size() > 3 && (name.ends_with(".so") || name.find(".so.") != std::string::npos)))
        files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      Candidate c;
      LoadResult r = screen(f, c);
      if (r.ok())
        out.push_back(std::move(c));
      else if (skipped)
        skipped->push_back(r.message);
    }
  }
  return out;
}

LoadResult PluginLoader::load(const fs::path& file) {
  for (const auto& lib : libraries_)
    if (fs::equivalent(lib->file, file)) return {};
  Candidate cand;
  if (LoadResult r = screen(file, cand); !r.ok()) return r;
  auto lib = std::make_unique<Library>();
  lib->file = file;
  try {
    lib->handle.load(file, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  } catch (const std::exception& e) {
    return {LoadStatus::load_failed, file.string() + ": could not be loaded (" + e.what() +
                                         "); check its dependencies with `ldd " + file.string() + "`"};
  }
  usph_entry_fn entry = nullptr;
  try {
    entry = reinterpret_cast<usph_entry_fn>(const_cast<void*>(lib->handle.get<const void*>(USPH_ENTRY_SYMBOL)));
  } catch (const std::exception& e) {
    return {LoadStatus::missing_entry, file.string() + ": entry '" USPH_ENTRY_SYMBOL "' not found (" + e.what() + ")"};
  }
  const usph_library_desc* raw = entry ? entry(USPH_ABI_MAJOR, USPH_ABI_MINOR, loader_host_api()) : nullptr;
  if (!raw)
    return {LoadStatus::invalid_descriptor, file.string() + ": the entry returned no library descriptor (NULL)"};
  LoadResult r = validate_and_register(*lib, raw, cand);
  if (!r.ok()) return r;
  libraries_.push_back(std::move(lib));
  return r;
}

LoadResult PluginLoader::validate_and_register(Library& lib, const usph_library_desc* raw, const Candidate& cand) {
  const std::string file = lib.file.string();
  if (LoadResult r = check_header(raw->struct_size, raw->abi_major, raw->abi_minor, sizeof(usph_library_desc),
                                  "library", file);
      !r.ok())
    return r;
  usph_library_desc ld{};
  std::memcpy(&ld, raw, raw->struct_size);
  if (ld.real_size != sizeof(usph_real))
    return {LoadStatus::abi_major_mismatch, file + ": built with " + std::to_string(ld.real_size) +
                                                "-byte reals, but this host uses " + std::to_string(sizeof(usph_real)) +
                                                "-byte reals (usph_real = double in ABI 1): rebuild it against SDK " +
                                                host_version()};
  const std::string lib_name = ld.name ? ld.name : "";
  if (lib_name.empty() || !ld.version)
    return {LoadStatus::invalid_descriptor, file + ": library descriptor has no name or version"};
  if (ld.behavior_count == 0 || !ld.behaviors)
    return {LoadStatus::invalid_descriptor, file + ": library '" + lib_name + "' declares no behaviors"};

  std::vector<std::unique_ptr<LoadedBehavior>> staged;
  std::set<std::string> seen;
  for (uint32_t b = 0; b < ld.behavior_count; ++b) {
    const usph_behavior_desc* bd = ld.behaviors[b];
    if (!bd) return {LoadStatus::invalid_descriptor, file + ": behavior " + std::to_string(b) + " is NULL"};
    const std::string where = "behavior " + std::to_string(b) + (bd->id ? " '" + std::string(bd->id) + "'" : "");
    if (LoadResult r = check_header(bd->struct_size, bd->abi_major, bd->abi_minor, sizeof(usph_behavior_desc), where, file);
        !r.ok())
      return r;
    auto lb = std::make_unique<LoadedBehavior>();
    std::memcpy(&lb->desc, bd, bd->struct_size);
    lb->desc.struct_size = sizeof(usph_behavior_desc);
    usph_behavior_desc& d = lb->desc;
    auto invalid = [&](const std::string& why) { return LoadResult{LoadStatus::invalid_descriptor, file + ": " + where + ": " + why}; };
    if (!is_identifier(d.id)) return invalid("id must be a C identifier such as 'fluid'");
    if (!d.version || !*d.version) return invalid("no version");
    if (!d.doc || !*d.doc) return invalid("no doc string (name the paper and equations it implements)");
    if (!(d.wide_support_factor == 0.0 || (d.wide_support_factor > 1.0 && d.wide_support_factor <= 4.0))) {
      std::ostringstream os;
      os << "wide_support_factor " << d.wide_support_factor << " is neither 0 (no wide list) nor in (1, 4]";
      return invalid(os.str());
    }
    std::string error;
    LoadStatus st = LoadStatus::ok;
    if (!copy_table(d.properties, d.property_count, lb->properties, "property", error, st) ||
        !copy_table(d.channels, d.channel_count, lb->channels, "channel", error, st) ||
        !copy_table(d.passes, d.pass_count, lb->passes, "pass", error, st))
      return {st, file + ": " + where + ": " + error};
    std::set<std::string> names;
    for (const auto& p : lb->properties) {
      if (!is_snake_case(p.name)) return invalid("property name must be snake_case");
      if (!names.insert(p.name).second) return invalid(std::string("property '") + p.name + "' declared twice");
      if (p.type < USPH_PROP_REAL || p.type > USPH_PROP_VEC3) return invalid(std::string("property '") + p.name + "' has unknown type " + std::to_string(p.type));
      if (!(p.min_value <= p.max_value)) {
        std::ostringstream os;
        os << "property '" << p.name << "' has min " << p.min_value << " > max " << p.max_value;
        return invalid(os.str());
      }
      if (p.type == USPH_PROP_ENUM && (!p.enum_values || !*p.enum_values)) return invalid(std::string("enum property '") + p.name + "' lists no values");
      if (!(p.flags & USPH_PROP_DERIVED) && p.type != USPH_PROP_ENUM) {
        const int comps = p.type == USPH_PROP_VEC3 ? 3 : 1;
        for (int c = 0; c < comps; ++c)
          if (!(p.default_value[c] >= p.min_value && p.default_value[c] <= p.max_value)) {
            std::ostringstream os;
            os << "property '" << p.name << "' default " << (comps > 1 ? "component " + std::to_string(c) + " " : "")
               << p.default_value[c] << " is outside its range [" << p.min_value << ", " << p.max_value << "]";
            return invalid(os.str());
          }
      }
    }
    for (const auto& c : lb->channels) {
      if (!is_identifier(c.name)) {
        if (c.name && std::strchr(c.name, '.')) return invalid("channel " + core::reserved_channel_reason(c.name));
        return invalid("channel name must be a C identifier");
      }
      if (const std::string why = core::reserved_channel_reason(c.name); !why.empty()) return invalid("channel " + why);
      if (c.type < USPH_CHANNEL_REAL || c.type > USPH_CHANNEL_PARTICLE_INDEX) return invalid(std::string("channel '") + c.name + "' has unknown type");
      if (c.components < 1 || c.components > 9) return invalid(std::string("channel '") + c.name + "' needs 1..9 components");
    }
    if (LoadResult r = check_channel_flags(d, bd->abi_minor, lb->channels, file + ": " + where + ": "); !r.ok()) return r;
    for (size_t k = 0; k < lb->passes.size(); ++k) {
      const auto& p = lb->passes[k];
      const std::string pn = p.name ? p.name : "#" + std::to_string(k);
      if (!p.name || !*p.name) return invalid("pass " + std::to_string(k) + " has no name");
      if (!p.kernel) return invalid("pass '" + pn + "' has no kernel");
      if (p.kind < USPH_PASS_PARTICLE || p.kind > USPH_PASS_CLUSTER) return invalid("pass '" + pn + "' has unknown kind " + std::to_string(p.kind));
      if (p.stage >= USPH_STAGE_COUNT || p.stage == USPH_STAGE_NEIGHBORS) return invalid("pass '" + pn + "' names stage " + std::to_string(p.stage) + ", which takes no behavior passes");
      if (p.flags & ~USPH_PASS_ON_DEMAND) return invalid("pass '" + pn + "' has unknown flags " + std::to_string(p.flags) + " (ABI " + host_version() + " knows USPH_PASS_ON_DEMAND = 1)");
    }
    if (d.hook_stages && !d.stage_hook) return invalid("hook_stages is set but stage_hook is NULL");
    if ((d.create == nullptr) != (d.destroy == nullptr)) return invalid("create and destroy must both be set or both NULL");
    if (!std::binary_search(cand.advertised_ids.begin(), cand.advertised_ids.end(), std::string(d.id)))
      return invalid(std::string("id '") + d.id + "' is not advertised; add USPH_ADVERTISE_BEHAVIOR(entry, " + d.id + ")");
    if (!seen.insert(d.id).second)
      return {LoadStatus::duplicate_id, file + ": behavior id '" + std::string(d.id) + "' is declared twice in library '" + lib_name + "'"};
    if (auto it = behaviors_.find(d.id); it != behaviors_.end())
      return {LoadStatus::duplicate_id, file + ": behavior id '" + std::string(d.id) + "' (version " + d.version +
                                            ") is already provided by " + it->second->file.string() + " (version " +
                                            it->second->desc.version + "); remove one of the two files from the plugin path"};
    d.properties = lb->properties.data();
    d.channels = lb->channels.data();
    d.passes = lb->passes.data();
    lb->file = lib.file;
    lb->library_name = lib_name;
    lb->library_version = ld.version;
    staged.push_back(std::move(lb));
  }
  if (ld.init) {
    char message[512] = {0};
    const usph_status st = ld.init(loader_host_api(), message, sizeof(message));
    if (st != USPH_OK) {
      message[sizeof(message) - 1] = 0;
      std::string ids;
      for (const auto& s : staged) ids += (ids.empty() ? "" : ", ") + std::string(s->desc.id);
      return {LoadStatus::init_failed, file + ": library '" + lib_name + "' (behaviors " + ids +
                                           ") failed to initialise (status " + std::to_string(st) + "): " +
                                           (message[0] ? message : "no reason given")};
    }
  }
  lib.name = lib_name;
  lib.version = ld.version;
  for (auto& s : staged) behaviors_.emplace(s->desc.id, std::move(s));
  return {};
}

LoadResult PluginLoader::load_behavior(const std::string& id, const std::vector<Candidate>& candidates) {
  if (find(id)) return {};
  bool any = false;
  for (const auto& c : candidates) {
    if (!std::binary_search(c.advertised_ids.begin(), c.advertised_ids.end(), id)) continue;
    any = true;
    if (LoadResult r = load(c.file); !r.ok()) return r;
  }
  if (any && find(id)) return {};
  std::vector<std::string> known;
  for (const auto& c : candidates) known.insert(known.end(), c.advertised_ids.begin(), c.advertised_ids.end());
  std::string msg = "no plugin provides behavior '" + id + "'";
  if (const std::string near = closest_name(id, known); !near.empty()) msg += "; did you mean '" + near + "'?";
  msg += " (searched:";
  for (const auto& d : search_) msg += " " + d.string();
  msg += "; available:";
  for (const auto& k : known) msg += " " + k;
  msg += "); put the plugin's folder in USPH_PLUGIN_PATH or the scene's plugin_paths";
  return {LoadStatus::not_a_plugin, msg};
}

const LoadedBehavior* PluginLoader::find(const std::string& id) const {
  auto it = behaviors_.find(id);
  return it == behaviors_.end() ? nullptr : it->second.get();
}

std::vector<const LoadedBehavior*> PluginLoader::behaviors() const {
  std::vector<const LoadedBehavior*> out;
  for (const auto& [id, b] : behaviors_) out.push_back(b.get());
  return out;
}

}  // namespace usph::host
