#include "study.hpp"

#include "granular_runout.hpp"
#include "plate_period.hpp"
#include "release_delay.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include <tbb/global_control.h>

#include "output.hpp"
#include <boost/dll/runtime_symbol_info.hpp>

#include "plugin_loader.hpp"
#include "scene.hpp"

namespace fs = std::filesystem;

namespace usph::host {

namespace {

struct Axis {
  std::string key;                  // scene key (particle_spacing, kernel, cfl, support_factor) or behavior.property
  std::vector<std::string> values;  // as written
};

struct Study {
  fs::path file, scene;
  std::string name, mode = "pareto", measure;
  fs::path reference;
  double end = 0.0, threshold = -1.0;
  // measure finer_run: the scene at reference_spacing is the reference; `quantity` of the first fluid set is
  // compared at `samples` evenly spaced times.
  double reference_spacing = 0.0;
  std::string quantity = "max_x";
  int samples = 10;
  // measure martin_moyce_front: "fit" (a release delay fitted per run, release_delay.hpp) or a fixed delay in T.
  std::string release_delay = "fit";
  double fixed_delay = 0.0;
  // measure plate_period: the plate's free length and thickness (m), and the probe particle's position.
  double plate_length = 0.0, plate_thickness = 0.0;
  std::array<double, 3> probe{};
  // measure granular_runout: the sand set, its column width L0 (m, standing on [0, L0]) and the reference
  // normalised runout the error is taken against.
  std::string runout_set;
  double column_width = 0.0, runout_reference = 0.0;
  int threads = 0;
  fs::path out;
  std::vector<Axis> grid;
};

std::string at(const std::string& file, const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": error: ";
}

const std::vector<std::string> quantities{"min_x", "min_y", "min_z", "max_x", "max_y", "max_z", "kinetic_energy",
                                          "max_speed"};

double to_number(const std::string& v) {
  try {
    return std::stod(v);
  } catch (const std::exception&) {
    return std::nan("");
  }
}

template <class Number>
void parse_finer_run(Study& st, const YAML::Node& s, const std::string& f, Number number) {
  if (!s["reference_spacing"])
    throw SceneError(at(f, s) + "measure finer_run needs 'reference_spacing' (m), the spacing of the reference run");
  st.reference_spacing = number(s["reference_spacing"], "reference_spacing");
  if (!(st.reference_spacing > 0))
    throw SceneError(at(f, s["reference_spacing"]) + "'reference_spacing' must be > 0 m");
  if (s["quantity"]) {
    st.quantity = s["quantity"].Scalar();
    if (std::find(quantities.begin(), quantities.end(), st.quantity) == quantities.end()) {
      std::string msg = at(f, s["quantity"]) + "unknown quantity '" + st.quantity + "'";
      if (auto near = closest_name(st.quantity, quantities); !near.empty()) msg += "; did you mean '" + near + "'?";
      throw SceneError(msg + " (expected min_x, min_y, min_z, max_x, max_y, max_z, kinetic_energy or max_speed)");
    }
  }
  if (s["samples"]) {
    const double n = number(s["samples"], "samples");
    if (!(n >= 1 && n <= 10000 && n == std::floor(n)))
      throw SceneError(at(f, s["samples"]) + "'samples' must be a whole number from 1 to 10000");
    st.samples = int(n);
  }
}

template <class Number>
void parse_plate_period(Study& st, const YAML::Node& s, const std::string& f, Number number) {
  for (const char* key : {"plate_length", "plate_thickness", "probe"})
    if (!s[key])
      throw SceneError(at(f, s) + "measure plate_period needs 'plate_length' and 'plate_thickness' (m) and 'probe' "
                       "([x, y] or [x, y, z] in m, the particle whose y is followed), missing '" + key + "'");
  st.plate_length = number(s["plate_length"], "plate_length");
  st.plate_thickness = number(s["plate_thickness"], "plate_thickness");
  if (!(st.plate_length > 0 && st.plate_thickness > 0))
    throw SceneError(at(f, s["plate_length"]) + "'plate_length' and 'plate_thickness' must be > 0 m");
  const YAML::Node p = s["probe"];
  if (!p.IsSequence() || p.size() < 2 || p.size() > 3)
    throw SceneError(at(f, p) + "expected [x, y] or [x, y, z] in m for 'probe'");
  for (size_t a = 0; a < p.size(); ++a) st.probe[a] = number(p[a], "probe");
}

template <class Number>
void parse_granular_runout(Study& st, const YAML::Node& s, const std::string& f, Number number) {
  for (const char* key : {"runout_set", "column_width", "runout_reference"})
    if (!s[key])
      throw SceneError(at(f, s) + "measure granular_runout needs 'runout_set' (the sand set), 'column_width' (m, the "
                       "column standing on x in [0, column_width]) and 'runout_reference' (the normalised runout the "
                       "error is taken against), missing '" + key + "'");
  st.runout_set = s["runout_set"].Scalar();
  st.column_width = number(s["column_width"], "column_width");
  st.runout_reference = number(s["runout_reference"], "runout_reference");
  if (!(st.column_width > 0 && st.runout_reference > 0))
    throw SceneError(at(f, s["column_width"]) + "'column_width' and 'runout_reference' must be > 0");
}

Study parse_study(const fs::path& file) {
  Study st;
  st.file = file;
  st.name = file.stem().string();
  const YAML::Node root = load_yaml_file(file, "study");
  const std::string f = file.string();
  if (!root.IsMap() || !root["study"] || !root["grid"])
    throw SceneError(f + ":1:1: error: expected a mapping with 'study' and 'grid'");
  for (auto it = root.begin(); it != root.end(); ++it)
    if (it->first.Scalar() != "study" && it->first.Scalar() != "grid")
      throw SceneError(at(f, it->first) + "unknown key '" + it->first.Scalar() + "' (expected study, grid)");
  const YAML::Node s = root["study"];
  const std::vector<std::string> keys{"scene",        "mode",           "measure", "reference", "reference_spacing",
                                      "quantity",     "samples",        "end",     "threshold", "threads",
                                      "output",       "release_delay",  "plate_length", "plate_thickness", "probe",
                                      "runout_set",   "column_width",   "runout_reference"};
  for (auto it = s.begin(); it != s.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) {
      std::string msg = at(f, it->first) + "unknown key '" + k + "' in 'study'";
      if (auto near = closest_name(k, keys); !near.empty()) msg += "; did you mean '" + near + "'?";
      throw SceneError(msg + " (expected one of: scene, mode, measure, reference, reference_spacing, quantity, samples, "
                             "end, threshold, threads, output, release_delay, plate_length, plate_thickness, probe, runout_set, "
                             "column_width, runout_reference)");
    }
  }
  if (!s["scene"]) throw SceneError(at(f, s) + "missing required key 'scene' in 'study'");
  st.scene = file.parent_path() / s["scene"].Scalar();
  if (s["mode"]) {
    st.mode = s["mode"].Scalar();
    if (st.mode != "pareto" && st.mode != "stability_map")
      throw SceneError(at(f, s["mode"]) + "unknown mode '" + st.mode + "' (expected pareto or stability_map)");
  }
  if (!s["measure"]) throw SceneError(at(f, s) + "missing required key 'measure' in 'study'");
  st.measure = s["measure"].Scalar();
  if (st.measure != "martin_moyce_front" && st.measure != "hydrostatic_profile" && st.measure != "finer_run" &&
      st.measure != "plate_period" && st.measure != "granular_runout")
    throw SceneError(at(f, s["measure"]) + "unknown measure '" + st.measure +
                     "' (expected martin_moyce_front, hydrostatic_profile, finer_run, plate_period or granular_runout)");
  if (st.measure == "martin_moyce_front") {
    if (!s["reference"]) throw SceneError(at(f, s) + "measure martin_moyce_front needs 'reference' (a T,Z CSV)");
    st.reference = file.parent_path() / s["reference"].Scalar();
  }
  if (const YAML::Node d = s["release_delay"]) {
    if (st.measure != "martin_moyce_front")
      throw SceneError(at(f, d) + "'release_delay' belongs to measure martin_moyce_front, not " + st.measure);
    st.release_delay = d.Scalar();
    if (st.release_delay != "fit") {
      char* rest = nullptr;
      st.fixed_delay = std::strtod(st.release_delay.c_str(), &rest);
      if (!rest || *rest || !(st.fixed_delay >= 0.0 && st.fixed_delay <= 1.0))
        throw SceneError(at(f, d) + "'release_delay' must be fit or a delay in T in [0, 1], got '" + st.release_delay + "'");
    }
  }
  auto number = [&](const YAML::Node& n, const char* key) {
    try {
      return n.as<double>();
    } catch (const YAML::BadConversion&) {
      throw SceneError(at(f, n) + "expected a number for '" + key + "', got '" + n.Scalar() + "'");
    }
  };
  if (s["end"]) st.end = number(s["end"], "end");
  if (s["threshold"]) st.threshold = number(s["threshold"], "threshold");
  if (s["threads"]) st.threads = int(number(s["threads"], "threads"));
  if (st.measure == "finer_run") parse_finer_run(st, s, f, number);
  if (st.measure == "plate_period") parse_plate_period(st, s, f, number);
  if (st.measure == "granular_runout") parse_granular_runout(st, s, f, number);
  st.out = s["output"] ? fs::path(s["output"].Scalar()) : fs::path("out") / ("study_" + st.name);
  const YAML::Node g = root["grid"];
  if (!g.IsMap() || g.size() == 0) throw SceneError(at(f, g) + "'grid' must map settings to lists of values");
  for (auto it = g.begin(); it != g.end(); ++it) {
    Axis a;
    a.key = it->first.Scalar();
    const std::vector<std::string> scene_keys{"particle_spacing", "kernel", "cfl", "support_factor", "threads"};
    if (a.key.find('.') == std::string::npos && std::find(scene_keys.begin(), scene_keys.end(), a.key) == scene_keys.end()) {
      std::string msg = at(f, it->first) + "unknown setting '" + a.key + "'";
      if (auto near = closest_name(a.key, scene_keys); !near.empty()) msg += "; did you mean '" + near + "'?";
      throw SceneError(msg + " (expected particle_spacing, kernel, cfl, support_factor, threads or BEHAVIOR.PROPERTY)");
    }
    const YAML::Node list = it->second;
    if (!list.IsSequence() || list.size() == 0)
      throw SceneError(at(f, list) + "expected a list of values for '" + a.key + "'");
    for (size_t k = 0; k < list.size(); ++k) a.values.push_back(list[k].Scalar());
    st.grid.push_back(std::move(a));
  }
  if (st.measure == "finer_run")
    for (const auto& a : st.grid)
      if (a.key == "particle_spacing")
        for (const auto& v : a.values)
          if (!(to_number(v) > st.reference_spacing))
            throw SceneError(at(f, g) + "particle_spacing " + v + " is not coarser than reference_spacing " +
                             std::to_string(st.reference_spacing) + ": the reference must be the finer run");
  if (st.mode == "stability_map" && st.grid.size() != 2)
    throw SceneError(at(f, g) + "a stability map sweeps exactly two settings, got " + std::to_string(st.grid.size()));
  return st;
}

struct Result {
  std::string id;
  std::vector<std::string> values;
  std::string status, diagnostic;
  double wall = 0, error = std::nan("");
  double release_delay = std::nan("");  // martin_moyce_front: the delay in T the error is measured with
  long long steps = 0, particles = 0, rejected = 0;
};

std::string csv_quote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// Minimal CSV reader for our own results file (quoted fields, no embedded newlines).
std::vector<std::vector<std::string>> read_csv(const fs::path& file) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row;
    std::string cell;
    bool quoted = false;
    for (size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted) {
        if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') cell += '"', ++i;
        else if (c == '"') quoted = false;
        else cell += c;
      } else if (c == '"') quoted = true;
      else if (c == ',') row.push_back(cell), cell.clear();
      else cell += c;
    }
    row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

// Applies one grid setting to a parsed scene (before plugins are resolved).
void apply(SceneSpec& scene, const std::string& key, const std::string& value, int& threads) {
  if (key == "particle_spacing") scene.spacing = std::stod(value);
  else if (key == "cfl") scene.cfl = std::stod(value);
  else if (key == "support_factor") scene.support_factor = std::stod(value);
  else if (key == "threads") threads = std::stoi(value);
  else if (key == "kernel") {
    if (value == "cubic_spline") scene.kernel = USPH_KERNEL_CUBIC_SPLINE;
    else if (value == "wendland_c2") scene.kernel = USPH_KERNEL_WENDLAND_C2;
    else throw SceneError("study: unknown kernel '" + value + "'");
  } else {
    const std::string behavior = key.substr(0, key.find('.')), property = key.substr(key.find('.') + 1);
    for (auto& b : scene.behaviors)
      if (b.name == behavior) {
        b.node[property] = YAML::Load(value);
        return;
      }
    throw SceneError("study: the scene has no behavior '" + behavior + "' (setting '" + key + "')");
  }
}

const core::ParticleSet* first_fluid(const core::Simulation& sim, int& index) {
  for (size_t s = 0; s < sim.sets().size(); ++s)
    if (!sim.sets()[s].boundary) return index = int(s), &sim.sets()[s];
  return nullptr;
}

// Mean relative error of the surge front against Martin & Moyce's (T, Z) over the points the run reaches, with the
// run shifted by the study's release delay (fitted per run by default): the run at T - dT against the experiment
// at T. The front is sampled every 0.02 in T so that it can be shifted.
double martin_moyce(core::Simulation& sim, const Study& st, double end, const SceneSpec& scene, Result& r) {
  std::ifstream in(st.reference);
  if (!in) throw std::runtime_error("cannot read the reference " + st.reference.string());
  FrontTrack ref;
  for (std::string line; std::getline(in, line);) {
    double T, Z;
    if (!line.empty() && std::isdigit(static_cast<unsigned char>(line[0])) && std::sscanf(line.c_str(), "%lf,%lf", &T, &Z) == 2)
      ref.emplace_back(T, Z);
  }
  int fluid = -1;
  first_fluid(sim, fluid);
  double a = 1.0;
  for (const auto& s : scene.sets)
    if (!s.boundary) {
      a = s.shape.max[0] - s.shape.min[0];
      break;
    }
  const double ts = std::sqrt(2.0 * 9.81 / a);
  auto front = [&] {
    double x = -1e300;
    const auto& ps = sim.particles();
    for (int32_t i = 0; i < ps.size(); ++i)
      if (ps.sets()[i] == fluid) x = std::max(x, ps.x(0)[i]);
    return x / a;
  };
  FrontTrack track{{0.0, front()}};
  const double T_end = end * ts;
  for (double T = 0.02; T <= T_end + 1e-9; T += 0.02) {
    sim.advance_to(std::min(end, T / ts));
    track.emplace_back(T, front());
  }
  sim.advance_to(end);
  if (st.release_delay == "fit") {
    const ReleaseDelayFit fit = fit_release_delay(track, ref, T_end);
    r.release_delay = fit.delay;
    if (fit.at_bound) r.diagnostic = "the fitted release delay lies at a bound of [0, 0.3]";
    return fit.errors.points ? fit.errors.mean : std::nan("");
  }
  r.release_delay = st.fixed_delay;
  const FrontErrors e = front_errors(track, ref, T_end, st.fixed_delay);
  return e.points ? e.mean : std::nan("");
}

// Pressure profile (10 layers) against rho0 g (H - y), normalised by rho0 g H, at the end.
double hydrostatic(core::Simulation& sim, double end) {
  sim.advance_to(end);
  int fluid = -1;
  first_fluid(sim, fluid);
  const auto& ps = sim.particles();
  const double* p = ps.channel(ps.pressure).reals();
  const double* rho0 = ps.channel(ps.rest_density).reals();
  double top = -1e300, r0 = 1000.0;
  for (int32_t i = 0; i < ps.size(); ++i)
    if (ps.sets()[i] == fluid) top = std::max(top, ps.x(1)[i]), r0 = rho0[i];
  const double H = top + 0.5 * sim.settings().spacing, g = 9.81;
  std::vector<double> ps_sum(10, 0.0), depth(10, 0.0);
  std::vector<int> count(10, 0);
  for (int32_t i = 0; i < ps.size(); ++i) {
    if (ps.sets()[i] != fluid) continue;
    const int l = std::clamp(int(ps.x(1)[i] / H * 10), 0, 9);
    ps_sum[size_t(l)] += p[i], depth[size_t(l)] += H - ps.x(1)[i], ++count[size_t(l)];
  }
  double s2 = 0.0;
  int used = 0;
  for (int l = 0; l < 10; ++l)
    if (count[size_t(l)]) {
      const double e = ps_sum[size_t(l)] / count[size_t(l)] - r0 * g * depth[size_t(l)] / count[size_t(l)];
      s2 += e * e, ++used;
    }
  return std::sqrt(s2 / std::max(1, used)) / (r0 * g * H);
}

// The first fluid set's `quantity` (as in stats.csv) at the simulation's current time.
double quantity_now(const core::Simulation& sim, const Study& st) {
  const std::string& quantity = st.quantity;
  int fluid = -1;
  first_fluid(sim, fluid);
  const auto& ps = sim.particles();
  const int dims = sim.settings().dimensions;
  const int axis = quantity.back() - 'x';
  const bool is_min = quantity.rfind("min_", 0) == 0, is_max = quantity.rfind("max_", 0) == 0 && quantity != "max_speed";
  if ((is_min || is_max) && axis >= dims)
    throw SceneError(st.file.string() + ": error: quantity '" + quantity + "' needs a 3D scene, and " +
                     st.scene.string() + " has dimensions: " + std::to_string(dims));
  const double* m = ps.channel(ps.mass).reals();
  double lo = 1e300, hi = -1e300, ke = 0.0, vmax = 0.0;
  for (int32_t i = 0; i < ps.size(); ++i) {
    if (ps.sets()[i] != fluid) continue;
    double v2 = 0.0;
    for (int k = 0; k < dims; ++k) v2 += ps.v(k)[i] * ps.v(k)[i];
    ke += 0.5 * m[i] * v2;
    vmax = std::max(vmax, std::sqrt(v2));
    if (is_min || is_max) lo = std::min(lo, ps.x(axis)[i]), hi = std::max(hi, ps.x(axis)[i]);
  }
  if (is_min) return lo;
  if (is_max) return hi;
  return quantity == "kinetic_energy" ? ke : vmax;
}

// `quantity` at t = 0 and at `samples` evenly spaced times up to `end`.
std::vector<double> sample_quantity(core::Simulation& sim, const Study& st, double end) {
  std::vector<double> q{quantity_now(sim, st)};
  for (int k = 1; k <= st.samples; ++k) {
    sim.advance_to(end * k / st.samples);
    q.push_back(quantity_now(sim, st));
  }
  return q;
}

// Mean of |q - q_ref| over the samples after t = 0, as a fraction of how far the reference's quantity moves from
// its initial value (of its largest |value| when it does not move).
double finer_run_error(const std::vector<double>& q, const std::vector<double>& ref) {
  double moved = 0.0, largest = 0.0, sum = 0.0;
  for (double r : ref) moved = std::max(moved, std::abs(r - ref[0])), largest = std::max(largest, std::abs(r));
  const double scale = moved > 0.0 ? moved : largest;
  for (size_t k = 1; k < q.size() && k < ref.size(); ++k) sum += std::abs(q[k] - ref[k]);
  return scale > 0 && ref.size() > 1 ? sum / double(ref.size() - 1) / scale : std::nan("");
}

// The study's scene with one run's settings applied and its plugins resolved through `loader`.
SceneSpec prepare_scene(const Study& st, const std::vector<std::string>& values, const StudyOptions& opt,
                        PluginLoader& loader, int& threads, double spacing = 0.0) {
  for (const auto& d : PluginLoader::default_search_path()) loader.add_search_dir(d);
  for (const auto& d : opt.plugin_dirs) loader.add_search_dir(d);
  SceneSpec scene = parse_scene(st.scene);
  threads = st.threads;
  for (size_t k = 0; k < values.size(); ++k) apply(scene, st.grid[k].key, values[k], threads);
  if (spacing > 0.0) {
    // Without a particle_spacing axis every run uses the scene's own spacing, which the reference must refine.
    const bool swept = std::any_of(st.grid.begin(), st.grid.end(), [](const Axis& a) { return a.key == "particle_spacing"; });
    if (!swept && !(scene.spacing > spacing)) {
      char msg[160];
      std::snprintf(msg, sizeof msg, ": error: reference_spacing %g is not finer than the particle_spacing %g of ",
                    spacing, scene.spacing);
      throw SceneError(st.file.string() + msg + st.scene.string() + ": the reference must be the finer run");
    }
    scene.spacing = spacing;
  }
  resolve_scene(scene, loader);
  return scene;
}

// The finer_run reference series: read from out/reference_run.csv when an earlier invocation computed it with the
// same settings, else run the scene at reference_spacing and write the file.
std::vector<double> reference_series(const Study& st, const StudyOptions& opt, const fs::path& out) {
  const fs::path file = out / "reference_run.csv";
  char tag[256];
  std::snprintf(tag, sizeof tag, "# finer_run reference: particle_spacing=%.9g, quantity=%s, samples=%d, end=%.9g",
                st.reference_spacing, st.quantity.c_str(), st.samples, st.end);
  if (std::ifstream in(file); in) {
    std::string line;
    std::vector<double> q;
    if (std::getline(in, line) && line == tag && std::getline(in, line))
      for (double t, v; std::getline(in, line) && std::sscanf(line.c_str(), "%lf,%lf", &t, &v) == 2;) q.push_back(v);
    if (int(q.size()) == st.samples + 1) {
      std::cout << "study: reference run from " << file.string() << "\n";
      return q;
    }
  }
  PluginLoader loader;
  int threads = 0;
  const SceneSpec scene = prepare_scene(st, {}, opt, loader, threads, st.reference_spacing);
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(threads));
  const double end = st.end > 0 ? st.end : scene.end;
  std::cout << "study: reference run at particle_spacing " << st.reference_spacing << " m" << std::endl;
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<core::Simulation> sim;
  std::vector<double> q;
  try {
    sim = build_simulation(scene);
    sim->setup();
    q = sample_quantity(*sim, st, end);
  } catch (const core::SimulationError& e) {
    throw std::runtime_error("study: the reference run (particle_spacing " + std::to_string(st.reference_spacing) +
                             ") failed, so no run can be measured against it: " + e.what());
  }
  std::ostringstream os;
  os << tag << "\ntime," << st.quantity << "\n";
  for (int k = 0; k <= st.samples; ++k) os << end * k / st.samples << "," << q[size_t(k)] << "\n";
  write_file_atomically(file, os.str());
  std::printf("study: reference run done: %d particles, %lld steps, wall %.2f s\n", int(sim->particles().size()),
              (long long)sim->steps(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return q;
}

Result run_one(const Study& st, const std::vector<std::string>& values, const StudyOptions& opt,
               const std::vector<double>& reference) {
  Result r;
  r.values = values;
  for (size_t k = 0; k < values.size(); ++k) r.id += (k ? "," : "") + st.grid[k].key + "=" + values[k];
  PluginLoader loader;
  int threads = 0;
  const SceneSpec scene = prepare_scene(st, values, opt, loader, threads);
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(threads));
  const double end = st.end > 0 ? st.end : scene.end;
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<core::Simulation> sim;
  try {
    sim = build_simulation(scene);
    sim->setup();
    if (st.measure == "martin_moyce_front") r.error = martin_moyce(*sim, st, end, scene, r);
    else if (st.measure == "hydrostatic_profile") r.error = hydrostatic(*sim, end);
    else if (st.measure == "plate_period") {
      const double theory = plate_theory_period(scene, st.plate_length, st.plate_thickness);
      r.error = std::abs(oscillation_period(*sim, st.probe, 1, end) - theory) / theory;
    }
    else if (st.measure == "granular_runout")
      r.error = std::abs(granular_runout(*sim, st.runout_set, st.column_width, end) - st.runout_reference) /
                st.runout_reference;
    else r.error = finer_run_error(sample_quantity(*sim, st, end), reference);
    r.status = (st.threshold >= 0 && !(r.error <= st.threshold)) ? "inaccurate" : "stable";
  } catch (const core::SimulationError& e) {
    r.status = "unstable";
    r.diagnostic = e.what();
  }
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (sim) r.steps = sim->steps(), r.particles = sim->particles().size(), r.rejected = sim->rejected_steps();
  return r;
}

std::string results_csv(const Study& st, const std::vector<Result>& results) {
  std::ostringstream os;
  os << "run";
  for (const auto& a : st.grid) os << "," << a.key;
  os << ",status,error,release_delay,wall_s,steps,rejected_steps,particles,diagnostic\n";
  for (const auto& r : results) {
    os << csv_quote(r.id);
    for (const auto& v : r.values) os << "," << csv_quote(v);
    char buf[200], delay[32] = "";
    if (std::isfinite(r.release_delay)) std::snprintf(delay, sizeof delay, "%.4f", r.release_delay);
    std::snprintf(buf, sizeof buf, ",%s,%.6g,%s,%.4f,%lld,%lld,%lld,", r.status.c_str(), r.error, delay, r.wall, r.steps,
                  r.rejected, r.particles);
    os << buf << csv_quote(r.diagnostic) << "\n";
  }
  return os.str();
}

}  // namespace

int run_study(const fs::path& study_file, const StudyOptions& opt) {
  const Study st = parse_study(study_file);
  const fs::path out = opt.out.empty() ? st.out : opt.out;
  fs::create_directories(out);
  const fs::path csv = out / "results.csv";
  // Resume: keep finished runs of an earlier, interrupted invocation.
  std::vector<Result> results;
  std::set<std::string> done;
  if (fs::exists(csv)) {
    const auto rows = read_csv(csv);
    for (size_t i = 1; i < rows.size(); ++i) {
      const auto& row = rows[i];
      if (row.size() != st.grid.size() + 9) continue;
      Result r;
      r.id = row[0];
      r.values.assign(row.begin() + 1, row.begin() + 1 + long(st.grid.size()));
      const size_t b = 1 + st.grid.size();
      r.status = row[b];
      r.error = row[b + 1].empty() ? std::nan("") : std::stod(row[b + 1]);
      r.release_delay = row[b + 2].empty() ? std::nan("") : std::stod(row[b + 2]);
      r.wall = std::stod(row[b + 3]);
      r.steps = std::stoll(row[b + 4]);
      r.rejected = std::stoll(row[b + 5]);
      r.particles = std::stoll(row[b + 6]);
      r.diagnostic = row[b + 7];
      done.insert(r.id);
      results.push_back(r);
    }
  }
  // The grid's Cartesian product, first axis slowest.
  std::vector<std::vector<std::string>> combos{{}};
  for (const auto& a : st.grid) {
    std::vector<std::vector<std::string>> next;
    for (const auto& c : combos)
      for (const auto& v : a.values) {
        auto e = c;
        e.push_back(v);
        next.push_back(e);
      }
    combos = next;
  }
  std::cout << "study " << st.name << ": " << combos.size() << " runs of " << st.scene.string() << " (" << st.mode
            << ", measure " << st.measure << "); " << done.size() << " finished earlier\n";
  int fresh = 0;
  std::vector<double> reference;
  for (size_t k = 0; k < combos.size(); ++k) {
    std::string id;
    for (size_t j = 0; j < combos[k].size(); ++j) id += (j ? "," : "") + st.grid[j].key + "=" + combos[k][j];
    if (done.count(id)) continue;
    if (opt.max_runs >= 0 && fresh >= opt.max_runs) {
      std::cout << "study: stopping after " << fresh << " new runs (--max-runs); run again to resume\n";
      return 0;
    }
    if (st.measure == "finer_run" && reference.empty()) reference = reference_series(st, opt, out);
    Result r = run_one(st, combos[k], opt, reference);
    ++fresh;
    std::printf("[%zu/%zu] %s: %s, error %.4g, wall %.2f s, %lld steps (%lld rejected), %lld particles%s%s\n", k + 1,
                combos.size(), r.id.c_str(), r.status.c_str(), r.error, r.wall, r.steps, r.rejected, r.particles,
                r.diagnostic.empty() ? "" : "; ",
                r.diagnostic.substr(0, 200).c_str());
    std::fflush(stdout);
    results.push_back(std::move(r));
    write_file_atomically(csv, results_csv(st, results));
  }
  write_file_atomically(csv, results_csv(st, results));
  std::cout << "study: results in " << csv.string() << "\n";
  if (!opt.charts) return 0;
  // The chart script of the install (share/usph/tools), else of the source tree this binary was built from.
  std::error_code ec;
  fs::path script = boost::dll::program_location(ec).parent_path().parent_path() / "share/usph/tools/study_charts.py";
  if (ec || !fs::exists(script)) script = fs::path(USPH_TOOLS_DIR) / "study_charts.py";
  const std::string cmd = "/usr/bin/python3 '" + script.string() + "' '" + csv.string() + "' '" + out.string() + "' " +
                          st.mode + " '" + st.name + "'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::cerr << "usph: error: the chart script failed (" << cmd << "); is python3-matplotlib installed?\n";
    return 1;
  }
  return 0;
}

}  // namespace usph::host
