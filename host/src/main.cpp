// usph: the command-line host: `usph run SCENE`, `usph check SCENE`, `usph render RUN_DIR`, `usph study STUDY`,
// `usph plugins [--json]`.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <optional>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include "allocator_policy.hpp"
#include "checkpoint.hpp"
#include "skin_follow.hpp"
#include "interrupt.hpp"
#include "mesh_output.hpp"
#include "output.hpp"
#include "plugin_loader.hpp"
#include "render_command.hpp"
#include "run_info.hpp"
#include "scene.hpp"
#include "study.hpp"

namespace fs = std::filesystem;
using namespace usph;

namespace {

std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          o += buf;
        } else {
          o += c;
        }
    }
  }
  return o;
}

std::string json_num(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream os;
  os << std::setprecision(12) << v;
  return os.str();
}

const char* prop_type(uint32_t t) {
  switch (t) {
    case USPH_PROP_REAL: return "real";
    case USPH_PROP_INT: return "int";
    case USPH_PROP_BOOL: return "bool";
    case USPH_PROP_ENUM: return "enum";
    case USPH_PROP_VEC3: return "vec3";
  }
  return "?";
}

const char* channel_type(uint32_t t) {
  switch (t) {
    case USPH_CHANNEL_REAL: return "real";
    case USPH_CHANNEL_INT32: return "int32";
    case USPH_CHANNEL_PARTICLE_INDEX: return "particle_index";
  }
  return "?";
}

std::vector<std::string> channel_flags(uint32_t f) {
  std::vector<std::string> out;
  out.push_back((f & USPH_CHANNEL_PERSISTENT) ? "persistent" : "scratch");
  if (f & USPH_CHANNEL_RAGGED) out.push_back("ragged");
  if (f & USPH_CHANNEL_NO_OUTPUT) out.push_back("no_output");
  if (f & USPH_CHANNEL_ON_REQUEST) out.push_back("on_request");
  return out;
}

const char* pass_kind(uint32_t k) {
  return k == USPH_PASS_PAIR ? "pair" : k == USPH_PASS_CLUSTER ? "cluster" : k == USPH_PASS_PARTICLE ? "particle" : "?";
}

const char* stage_name(uint32_t s) {
  static const char* names[USPH_STAGE_COUNT] = {"setup", "neighbors", "begin", "density", "state",
                                                "forces", "clusters", "solve", "integrate", "end"};
  return s < USPH_STAGE_COUNT ? names[s] : "?";
}

std::vector<std::string> hook_stages(uint32_t bits) {
  std::vector<std::string> out;
  for (uint32_t s = 0; s < USPH_STAGE_COUNT; ++s)
    if ((bits >> s) & 1u) out.push_back(stage_name(s));
  return out;
}

void setup_loader(host::PluginLoader& loader, const std::vector<std::string>& extra) {
  for (const auto& d : host::PluginLoader::default_search_path()) loader.add_search_dir(d);
  for (const auto& d : extra) loader.add_search_dir(d);
}

int cmd_plugins(bool json, const std::vector<std::string>& extra) {
  host::PluginLoader loader;
  setup_loader(loader, extra);
  std::vector<std::string> skipped;
  const auto candidates = loader.discover(&skipped);
  std::vector<std::string> failures;
  for (const auto& c : candidates)
    if (auto r = loader.load(c.file); !r.ok()) failures.push_back(std::string(host::to_string(r.status)) + ": " + r.message);
  const auto behaviors = loader.behaviors();
  if (json) {
    std::cout << "{\"search_path\": [";
    for (size_t i = 0; i < loader.search_path().size(); ++i)
      std::cout << (i ? ", " : "") << "\"" << json_escape(loader.search_path()[i].string()) << "\"";
    std::cout << "],\n \"builtin_channels\": [";
    for (size_t i = 0; i < core::builtin_channel_names().size(); ++i)
      std::cout << (i ? ", " : "") << "\"" << core::builtin_channel_names()[i] << "\"";
    std::cout << "],\n \"plugins\": [\n";
    for (size_t b = 0; b < behaviors.size(); ++b) {
      const auto& d = behaviors[b]->desc;
      std::cout << "  {\"id\": \"" << json_escape(d.id) << "\", \"version\": \"" << json_escape(d.version)
                << "\", \"library\": \"" << json_escape(behaviors[b]->library_name) << "\", \"file\": \""
                << json_escape(behaviors[b]->file.string()) << "\", \"doc\": \"" << json_escape(d.doc)
                << "\",\n   \"properties\": [";
      for (uint32_t k = 0; k < d.property_count; ++k) {
        const auto& p = d.properties[k];
        std::cout << (k ? ",\n    " : "\n    ") << "{\"name\": \"" << json_escape(p.name) << "\", \"type\": \""
                  << prop_type(p.type) << "\", \"unit\": \"" << json_escape(p.unit ? p.unit : "") << "\", \"default\": [";
        const int comps = p.type == USPH_PROP_VEC3 ? 3 : 1;
        for (int c = 0; c < comps; ++c)
          std::cout << (c ? ", " : "") << ((p.flags & USPH_PROP_DERIVED) ? "null" : json_num(p.default_value[c]));
        std::cout << "], \"min\": " << json_num(p.min_value) << ", \"max\": " << json_num(p.max_value)
                  << ", \"animatable\": " << ((p.flags & USPH_PROP_ANIMATABLE) ? "true" : "false")
                  << ", \"per_particle\": " << ((p.flags & USPH_PROP_PER_PARTICLE) ? "true" : "false")
                  << ", \"derived_when_absent\": " << ((p.flags & USPH_PROP_DERIVED) ? "true" : "false");
        if (p.type == USPH_PROP_ENUM) std::cout << ", \"values\": \"" << json_escape(p.enum_values) << "\"";
        if (p.unit_2d) std::cout << ", \"unit_2d\": \"" << json_escape(p.unit_2d) << "\"";
        std::cout << ", \"doc\": \"" << json_escape(p.doc ? p.doc : "") << "\"}";
      }
      std::cout << "],\n   \"channels\": [";
      for (uint32_t k = 0; k < d.channel_count; ++k) {
        const auto& c = d.channels[k];
        std::cout << (k ? ",\n    " : "\n    ") << "{\"name\": \"" << json_escape(c.name) << "\", \"type\": \""
                  << channel_type(c.type) << "\", \"components\": " << c.components << ", \"flags\": [";
        const auto flags = channel_flags(c.flags);
        for (size_t f = 0; f < flags.size(); ++f) std::cout << (f ? ", " : "") << "\"" << flags[f] << "\"";
        std::cout << "], \"unit\": \"" << json_escape(c.unit ? c.unit : "") << "\", \"default\": "
                  << json_num(c.default_value) << ", \"doc\": \"" << json_escape(c.doc ? c.doc : "") << "\"}";
      }
      std::cout << "],\n   \"passes\": [";
      for (uint32_t k = 0; k < d.pass_count; ++k) {
        const auto& p = d.passes[k];
        std::cout << (k ? ", " : "") << "{\"name\": \"" << json_escape(p.name) << "\", \"kind\": \"" << pass_kind(p.kind)
                  << "\", \"stage\": \"" << stage_name(p.stage) << "\""
                  << ((p.flags & USPH_PASS_ON_DEMAND) ? ", \"on_demand\": true" : "") << "}";
      }
      std::cout << "],\n   \"hooks\": [";
      const auto hooks = hook_stages(d.stage_hook ? d.hook_stages : 0);
      for (size_t h = 0; h < hooks.size(); ++h) std::cout << (h ? ", " : "") << "\"" << hooks[h] << "\"";
      std::cout << "], \"max_dt\": " << (d.max_dt ? "true" : "false") << ", \"instance_state\": "
                << (d.create ? "true" : "false") << "}" << (b + 1 < behaviors.size() ? "," : "") << "\n";
    }
    std::cout << " ],\n \"errors\": [";
    for (size_t i = 0; i < failures.size(); ++i) std::cout << (i ? ", " : "") << "\"" << json_escape(failures[i]) << "\"";
    std::cout << "]}\n";
  } else {
    std::cout << "search path:";
    for (const auto& d : loader.search_path()) std::cout << " " << d.string();
    std::cout << "\nbuilt-in channels (every behavior reads and writes them through usph_pass_context; a behavior's "
                 "own channel may not take these names):";
    for (const auto& n : core::builtin_channel_names()) std::cout << " " << n;
    std::cout << "\n";
    for (const auto* b : behaviors) {
      const auto& d = b->desc;
      std::cout << "\n" << d.id << " " << d.version << "  (" << b->file.string() << ")\n  " << d.doc << "\n";
      for (uint32_t k = 0; k < d.property_count; ++k) {
        const auto& p = d.properties[k];
        std::cout << "  - " << p.name << " [" << prop_type(p.type) << ", " << (p.unit ? p.unit : "") << "] default ";
        if (p.flags & USPH_PROP_DERIVED)
          std::cout << "derived";
        else if (p.type == USPH_PROP_VEC3)
          std::cout << "[" << p.default_value[0] << ", " << p.default_value[1] << ", " << p.default_value[2] << "]";
        else
          std::cout << p.default_value[0];
        if (p.type == USPH_PROP_ENUM)
          std::cout << " of " << p.enum_values;
        else
          std::cout << ", range [" << p.min_value << ", " << p.max_value << "]";
        if (p.unit_2d) std::cout << ", in 2D " << p.unit_2d;
        std::cout << ((p.flags & USPH_PROP_ANIMATABLE) ? ", animatable" : "") << ": " << (p.doc ? p.doc : "") << "\n";
      }
      for (uint32_t k = 0; k < d.channel_count; ++k) {
        const auto& c = d.channels[k];
        std::cout << "  channel " << c.name << " [" << channel_type(c.type) << " x" << c.components;
        for (const auto& f : channel_flags(c.flags)) std::cout << ", " << f;
        std::cout << ", " << (c.unit ? c.unit : "") << "]: " << (c.doc ? c.doc : "") << "\n";
      }
      std::cout << "  passes:";
      for (uint32_t k = 0; k < d.pass_count; ++k)
        std::cout << (k ? "," : "") << " " << d.passes[k].name << " (" << pass_kind(d.passes[k].kind) << ", "
                  << stage_name(d.passes[k].stage) << ((d.passes[k].flags & USPH_PASS_ON_DEMAND) ? ", on demand" : "")
                  << ")";
      const auto hooks = hook_stages(d.stage_hook ? d.hook_stages : 0);
      if (!hooks.empty()) {
        std::cout << "; hooks:";
        for (const auto& h : hooks) std::cout << " " << h;
      }
      if (d.max_dt) std::cout << "; limits the time step";
      std::cout << "\n";
    }
    for (const auto& f : failures) std::cout << "\nfailed to load: " << f << "\n";
  }
  return failures.empty() ? 0 : 2;
}

host::SceneSpec load_scene(const std::string& file, host::PluginLoader& loader, const std::vector<std::string>& extra) {
  setup_loader(loader, extra);
  host::SceneSpec scene = host::parse_scene(file);
  host::resolve_scene(scene, loader);
  return scene;
}

int cmd_check(const std::string& file, const std::vector<std::string>& extra) {
  host::PluginLoader loader;
  host::SceneSpec scene = load_scene(file, loader, extra);
  auto sim = host::build_simulation(scene);
  // What `run` does before the first stage: merge the channel tables, plan the blend, create the instances, and
  // load the mesh module when the scene writes meshes.
  sim->prepare();
  const host::MeshWriter meshes(scene, std::filesystem::path());
  std::cout << file << ": ok: " << scene.dimensions << "D, " << sim->particles().size() << " particles in "
            << scene.sets.size() << " sets, " << scene.behaviors.size() << " behaviors, end " << scene.end << " s\n";
  std::cout << "  particles per set (hollow boxes with an open top, and cut shapes, counted whole): "
            << host::particle_budget(scene) << "\n";
  return 0;
}

std::string clock_text(double s) {
  const long t = long(std::lround(s));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

// The run's closing lines: where the stepping time went, then the summary.
void print_summary(const core::Simulation& sim, const host::MeshWriter& meshes, const host::FrameWriter& writer,
                   int64_t frames, double wall, const char* how = "done") {
  if (sim.steps() > 0) {
    // Where the stepping time went, per step (neighbor search, then each stage with passes).
    static const char* names[USPH_STAGE_COUNT] = {"setup", "neighbors", "begin", "density", "state",
                                                  "forces", "clusters", "solve", "integrate", "end"};
    std::printf("usph: per step:");
    const double n = double(sim.steps());
    const auto& parts = sim.neighbor_parts();
    std::printf(" neighbors %.3f ms (sort %.3f, permute %.3f, lists %.3f", 1e3 * sim.neighbor_seconds() / n,
                1e3 * parts.sort / n, 1e3 * parts.permute / n, 1e3 * parts.lists / n);
    if (parts.wide > 0.0) std::printf(", wide lists %.3f", 1e3 * parts.wide / n);
    std::printf(")");
    for (uint32_t st = USPH_STAGE_BEGIN; st < USPH_STAGE_COUNT; ++st)
      if (sim.stage_seconds(st) > 0.0) std::printf(", %s %.3f ms", names[st], 1e3 * sim.stage_seconds(st) / n);
    std::printf("; mean neighbors %.1f\n", sim.mean_neighbors());
  }
  if (meshes.enabled() && meshes.particles_meshed() > 0)
    std::printf("usph: meshes: %.1f ms per frame, %.1f ms per 100k particles meshed\n",
                1e3 * meshes.seconds() / double(frames + 1), 1e8 * meshes.seconds() / double(meshes.particles_meshed()));
  const std::string extra_stats = sim.behavior_summaries();
  std::printf("usph: %s: %d particles, %lld steps, %.6g s simulated, wall %.3f s, %.4f ms/step (stepping only)%s%s; output %s\n",
              how, sim.particles().size(), (long long)sim.steps(), sim.time(), wall,
              sim.steps() ? 1e3 * sim.stepping_seconds() / double(sim.steps()) : 0.0, extra_stats.empty() ? "" : "; ",
              extra_stats.c_str(), writer.main_output().string().c_str());
  std::fflush(stdout);
}

struct RunOptions {
  std::string out;
  int threads = 0;
  double end = 0.0;
  bool quiet = false, check_passes = false, check_writes = false;
  bool resume = false;
  std::string resume_dir;  // empty: the run's output folder
};

int cmd_run(const std::string& file, const RunOptions& opt, const std::vector<std::string>& extra) {
  std::unique_ptr<tbb::global_control> limit;
  if (opt.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(opt.threads));
  host::PluginLoader loader;
  host::SceneSpec scene = load_scene(file, loader, extra);
  if (opt.end > 0.0) scene.end = opt.end;
  if (!opt.out.empty()) scene.output_dir = opt.out;
  if (opt.resume && !opt.resume_dir.empty()) {
    if (!opt.out.empty() && fs::path(opt.out) != fs::path(opt.resume_dir))
      throw std::runtime_error("--resume " + opt.resume_dir + " and --out " + opt.out +
                               " name different folders: a resumed run writes on in the folder of its checkpoint");
    scene.output_dir = opt.resume_dir;
  }
  scene.check_passes = opt.check_passes;
  scene.check_writes = opt.check_writes;
  auto sim = host::build_simulation(scene);
  sim->set_log([](int level, const std::string& msg) {
    std::cerr << "usph: " << (level >= USPH_LOG_ERROR ? "error: " : level == USPH_LOG_WARNING ? "warning: " : "") << msg << "\n";
  });
  const host::RunIdentity identity = host::identity_of(scene);
  std::optional<host::Checkpoint> from;
  if (opt.resume) {
    from = host::load_newest_checkpoint(scene.output_dir, identity, std::cerr);
    sim->restore(from->simulation_state);
  } else {
    sim->setup();
  }
  const int nthreads = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  std::cout << "usph: scene " << file << ", " << nthreads << " threads\n";
  std::cout << "plugins loaded:";
  std::vector<std::string> shown;
  for (const auto& b : scene.behaviors)
    if (std::find(shown.begin(), shown.end(), b.plugin) == shown.end()) {
      shown.push_back(b.plugin);
      std::cout << "\n  " << b.loaded->desc.id << " " << b.loaded->desc.version << " (" << b.loaded->file.string() << ")";
    }
  // --quiet keeps what was loaded and the summary; the plan (passes per stage, channels) is for a normal run.
  std::cout << "\n" << (opt.quiet ? std::string() : sim->describe_plan()) << std::flush;

  host::FrameWriter writer(scene.output_dir, scene.output_format == "vtk");
  if (from) {
    writer.restore_state(from->output_state);
    const int removed = writer.tidy_for_resume(int(from->frame));
    std::cout << "usph: resuming from " << from->file.string() << " at t = " << from->time << " s (frame "
              << from->frame << ", step " << from->steps << ")";
    if (removed > 0) std::cout << "; removed " << removed << " files the interrupted run left past it";
    std::cout << "\n";
  } else if (const int removed = writer.remove_earlier_run(); removed > 0 && !opt.quiet) {
    // A shorter rerun into the same folder must not leave the earlier run's later frames beside the new series.
    std::cout << "usph: removed " << removed << " files of an earlier run from " << writer.dir().string() << "\n";
  }
  host::write_run_info(host::run_info_of(scene), writer.dir());
  host::MeshWriter meshes(scene, writer.dir());
  host::SkinFollow follow(scene, *sim, writer.dir(), from ? from->time : -1.0);
  if (!from) {
    writer.write(*sim, 0);
    meshes.write(*sim, 0);
    follow.record(*sim);
  }
  host::Checkpointer checkpoints(scene, writer.dir(), identity);
  if (scene.checkpoint.enabled)
    if (const std::string lost = sim->unsaved_instances(); !lost.empty())
      std::cerr << "usph: warning: " << lost << " keep per-instance state they cannot save (ABI before 1.3, no "
                << "save_state): a run resumed from a checkpoint restarts them from create()\n";
  const bool tty = !opt.quiet && ::isatty(STDERR_FILENO);
  const int64_t frames = std::max<int64_t>(1, int64_t(std::ceil(scene.end * scene.fps - 1e-9)));
  const auto wall0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(); };
  const int64_t steps0 = sim->steps();
  double last_draw = -1.0;
  int64_t frame = 0;
  auto progress = [&](bool force) {
    const double now = elapsed();
    if (!force && now - last_draw < 0.25) return;
    last_draw = now;
    const double done = sim->time() / scene.end;
    const double sps = now > 0 ? double(sim->steps() - steps0) / now : 0.0;
    const double eta = done > 0 ? now * (1.0 - done) / done : 0.0;
    std::fprintf(stderr, "\r  t %.4f / %.4f s  frame %lld/%lld  %.1f steps/s  dt %.2e s  ETA %s   ", sim->time(),
                 scene.end, (long long)frame, (long long)frames, sps, sim->last_dt(), clock_text(eta).c_str());
    std::fflush(stderr);
  };
  host::InterruptGuard interrupts;
  std::atomic<bool>& pause = host::InterruptGuard::pause_flag();
  sim->set_interrupt(&pause);
  sim->set_step_observer([&] {
    if (tty) progress(false);
    if (checkpoints.due_by_clock()) pause.store(true);
  });
  // Ctrl-C or SIGTERM: a checkpoint at the step reached, the summary and how to go on, then 128 + the signal.
  auto stop_for_signal = [&](int64_t last_frame) {
    if (tty) std::fputs("\n", stderr);
    const fs::path saved = checkpoints.write(*sim, writer, last_frame);
    print_summary(*sim, meshes, writer, frames, elapsed(), "interrupted");
    const int sig = host::InterruptGuard::signal_received();
    std::cerr << "usph: interrupted by " << (sig == SIGTERM ? "SIGTERM" : "SIGINT") << " at t = " << sim->time()
              << " s (frame " << last_frame << " of " << frames << " written); state saved to " << saved.string()
              << "\nusph: resume with: usph run " << file << " --resume " << writer.dir().string() << "\n";
    return 128 + sig;
  };
  try {
    for (frame = from ? from->frame + 1 : 1; frame <= frames; ++frame) {
      const double t = std::min(scene.end, double(frame) / scene.fps);
      while (!sim->advance_to(t)) {
        if (host::InterruptGuard::signal_received()) return stop_for_signal(frame - 1);
        // Paused by the wall clock: a checkpoint between steps, then on to the frame.
        checkpoints.write(*sim, writer, frame - 1);
        pause.store(host::InterruptGuard::signal_received() != 0);
      }
      writer.write(*sim, int(frame));
      meshes.write(*sim, int(frame));
      follow.record(*sim);
      if (host::InterruptGuard::signal_received()) return stop_for_signal(frame);
      if (checkpoints.due_after_frame(frame) || checkpoints.due_by_clock()) checkpoints.write(*sim, writer, frame);
      if (tty)
        progress(true);
      else if (!opt.quiet)
        std::cout << "frame " << frame << "/" << frames << "  t = " << sim->time() << " s  steps " << sim->steps()
                  << "  dt " << sim->last_dt() << " s (" << core::to_string(sim->last_limit()) << ")\n" << std::flush;
    }
  } catch (const core::SimulationError&) {
    if (tty) std::fputs("\n", stderr);
    std::cerr << "usph: output so far is in " << writer.dir().string() << " (frames up to t = " << sim->time() << " s)\n";
    throw;
  }
  if (tty) std::fputs("\n", stderr);
  print_summary(*sim, meshes, writer, frames, elapsed());
  if (follow.active()) std::cout << follow.summary() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  usph::host::return_large_blocks_to_the_system();
  CLI::App app{"usph: unified SPH simulator (Lenaerts & Dutre 2009 architecture)"};
  app.require_subcommand(1);
  std::vector<std::string> plugin_dirs;
  app.add_option("--plugin-path", plugin_dirs, "extra plugin folder (repeatable), searched after USPH_PLUGIN_PATH");

  std::string scene;
  RunOptions ro_run;
  bool json = false;
  CLI::App* run = app.add_subcommand("run", "run a scene, writing VTK frames, a .pvd series and stats.csv");
  run->add_option("scene", scene, "scene YAML file")->required();
  run->add_option("--out", ro_run.out, "output folder (default: the scene's output.dir, else out/<scene name>)");
  run->add_option("--threads", ro_run.threads, "worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  run->add_option("--end", ro_run.end, "override the scene's end time, s")->check(CLI::PositiveNumber);
  run->add_flag("--quiet", ro_run.quiet, "no per-frame lines or progress");
  CLI::Option* resume = run->add_option("--resume", ro_run.resume_dir,
                                        "continue from the newest valid checkpoint in DIR (default: the run's output "
                                        "folder), written by output.checkpoint or by Ctrl-C")
                            ->expected(0, 1);
  run->add_flag("--check-writes", ro_run.check_writes,
                "debug the gather-only contract: run each kernel's chunks one after another and stop, naming the "
                "behavior, pass, particle and channel, when a kernel changes a particle outside its range (slow)");
  run->add_flag("--check-passes", ro_run.check_passes,
                "check every pass's outputs for NaN or infinity on every step (slower), so a blow-up names the pass "
                "that wrote the first non-finite value; without it only the retry after a non-finite step is checked");
  CLI::App* check = app.add_subcommand("check", "validate a scene without running it");
  check->add_option("scene", scene, "scene YAML file")->required();
  std::string study_file, study_out;
  int max_runs = -1;
  bool no_charts = false;
  CLI::App* study = app.add_subcommand("study", "run a scene over a grid of settings: results.csv and charts");
  study->add_option("study", study_file, "study YAML file")->required();
  study->add_option("--out", study_out, "output folder (default: the study's output, else out/study_<name>)");
  study->add_option("--max-runs", max_runs, "stop after this many new runs (resume later)");
  study->add_flag("--no-charts", no_charts, "write results.csv only");
  render::RenderOptions ro;
  std::string size = "960x540", range;
  CLI::App* rend = app.add_subcommand("render", "draw a run's frames to PNG (headless), optionally an mp4 movie");
  rend->add_option("run_dir", ro.run_dir, "output folder of `usph run` (holds run.yaml and particles.pvd)")->required();
  rend->add_option("--out", ro.out_dir, "folder for render_NNNNN.png (default RUN_DIR/render)");
  rend->add_option("--color", ro.colour, "velocity, density, temperature or weight:BEHAVIOR (default velocity)");
  rend->add_option("--size", size, "image size WxH in pixels (default 960x540)");
  rend->add_option("--frame", ro.frame, "draw only this frame index (negative counts from the end: -1 is the last)");
  rend->add_option("--boundary", ro.boundary, "show, hide or auto (2D: every wall; 3D: the walls seen from inside, a cutaway)")
      ->check(CLI::IsMember({"show", "hide", "auto"}));
  rend->add_option("--hide", ro.hide, "a set not to draw (repeatable), e.g. control particles inside a fluid")->allow_extra_args(false);
  rend->add_option("--radius", ro.radius, "particle radius in spacings (default 0.75, which covers a lattice seen face-on)")->check(CLI::Range(0.1, 4.0));
  rend->add_option("--range", range, "colour range LO:HI (default: the frames' own range; weights 0:1)");
  rend->add_flag("--movie", ro.movie, "join the frames into movie.mp4 with ffmpeg");
  rend->add_flag("--quiet", ro.quiet, "print nothing on success");
  CLI::App* plugins = app.add_subcommand("plugins", "list discovered plugins with their properties");
  plugins->add_flag("--json", json, "machine-readable output");
  CLI11_PARSE(app, argc, argv);

  try {
    if (*run) {
      ro_run.resume = resume->count() > 0;
      return cmd_run(scene, ro_run, plugin_dirs);
    }
    if (*check) return cmd_check(scene, plugin_dirs);
    if (*plugins) return cmd_plugins(json, plugin_dirs);
    if (*rend) {
      if (std::sscanf(size.c_str(), "%dx%d", &ro.width, &ro.height) != 2) {
        std::cerr << "usph: error: --size '" << size << "' is not WxH (for example 960x540)\n";
        return 1;
      }
      if (!range.empty()) {
        double lo = 0, hi = 0;
        if (std::sscanf(range.c_str(), "%lf:%lf", &lo, &hi) != 2 || !(hi > lo)) {
          std::cerr << "usph: error: --range '" << range << "' is not LO:HI with HI > LO (for example 0:2.5)\n";
          return 1;
        }
        ro.range = std::make_pair(lo, hi);
      }
      return render::run_render(ro, std::cout, std::cerr);
    }
    if (*study) {
      host::StudyOptions opt;
      opt.out = study_out;
      opt.max_runs = max_runs;
      opt.plugin_dirs = plugin_dirs;
      opt.charts = !no_charts;
      return host::run_study(study_file, opt);
    }
  } catch (const host::SceneError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const core::SimulationError& e) {
    std::cerr << "usph: error: " << e.what() << "\n";
    // A plugin failure or an impossible setup is fixed in the plugin or the scene (2); a stopped run is 3.
    const bool setup = dynamic_cast<const core::PluginError*>(&e) || dynamic_cast<const core::SetupError*>(&e);
    return setup ? 2 : 3;
  } catch (const std::exception& e) {
    std::cerr << "usph: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
