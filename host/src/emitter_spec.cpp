// A set's `emit`: where new particles appear (a nozzle shape or another set's surface), how fast and how many, and
// when; checked here so that a bad emitter is a scene error with file:line:column, not a run that fills memory.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scene_parser.hpp"

namespace usph::host {

namespace {
double norm(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
}  // namespace

EmitSpec parse_emit(const Parser& p, const YAML::Node& n, int dims) {
  p.expect_map(n, "'emit'");
  p.check_keys(n, {"from", "velocity", "rate", "start", "end"}, "'emit'");
  EmitSpec e;
  e.pos = Parser::pos(n);
  const YAML::Node from = p.required(n, "from", "'emit'");
  e.from_pos = Parser::pos(from);
  if (from.IsScalar()) e.from_set = from.Scalar();
  else if (from.IsMap()) e.shape = parse_shape(p, from, dims);
  else p.fail(from, "expected a shape {box: ...}, {sphere: ...}, {sheet: ...} or a set name for 'from', got " + Parser::describe(from));
  if (n["velocity"]) e.velocity = p.vec(n["velocity"], "velocity", dims);
  if (n["rate"]) e.rate = p.number_in(n["rate"], "rate", 0.0, 1e9, true, "particles per second > 0");
  if (n["start"]) e.start = p.number_in(n["start"], "start", 0.0, 1e300, false, "a time in s (>= 0)");
  if (n["end"]) e.end = p.number_in(n["end"], "end", 0.0, 1e300, false, "a time in s (>= 0)");
  if (n["end"] && !(e.end > e.start)) p.fail(n["end"], "an emitter's 'end' must come after its 'start'");
  if (e.rate == 0.0 && !(norm(e.velocity) > 0.0))
    p.fail(n["velocity"] ? n["velocity"] : n, "an emitter without 'rate' places a layer at its sites every d / |velocity| "
                                               "seconds: expected a 'velocity' other than zero, or a 'rate' in particles/s");
  return e;
}

void check_emitters(const Parser& p, const YAML::Node& sets_node, const SceneSpec& scene) {
  for (const SetSpec& set : scene.sets) {
    if (!set.emit) continue;
    const YAML::Node n = sets_node[set.name];
    if (set.boundary) p.fail(n["emit"], "boundary set '" + set.name + "' is static: an emitter adds particles that move");
    const EmitSpec& e = *set.emit;
    if (e.from_set.empty()) continue;
    if (e.from_set == set.name)
      p.fail(n["emit"]["from"], "set '" + set.name + "' cannot emit from its own particles (each emission would add sites "
                                "for the next): name another set");
    std::vector<std::string> names;
    bool found = false;
    for (const SetSpec& o : scene.sets) names.push_back(o.name), found |= o.name == e.from_set;
    if (!found) {
      std::string msg = "emitter of set '" + set.name + "' emits from set '" + e.from_set + "', which the scene does not define";
      if (const std::string near = closest_name(e.from_set, names); !near.empty()) msg += "; did you mean '" + near + "'?";
      p.fail(n["emit"]["from"], msg);
    }
  }
}

namespace {
int index_of_set(const SceneSpec& scene, const std::string& name) {
  for (size_t k = 0; k < scene.sets.size(); ++k)
    if (scene.sets[k].name == name) return int(k);
  return -1;
}
std::string at(const SceneSpec& scene, const SourcePos& pos) {
  return scene.file.string() + ":" + std::to_string(pos.line) + ":" + std::to_string(pos.column) + ": error: ";
}
}  // namespace

void add_emitters(const SceneSpec& scene, core::Simulation& sim, const std::vector<int>& set_index) {
  for (size_t k = 0; k < scene.sets.size(); ++k) {
    const SetSpec& set = scene.sets[k];
    if (!set.emit) continue;
    const EmitSpec& e = *set.emit;
    // A body (a per-cluster behavior) is fixed at setup: it cannot take particles later.
    for (const BehaviorUse& u : set.behaviors)
      for (const BehaviorSpec& b : scene.behaviors)
        if (b.name == u.name && b.loaded)
          for (uint32_t pi = 0; pi < b.loaded->desc.pass_count; ++pi)
            if (b.loaded->desc.passes[pi].kind == USPH_PASS_CLUSTER)
              throw SceneError(at(scene, e.pos) + "set '" + set.name + "' carries '" + b.name + "' (plugin '" +
                               b.loaded->desc.id + "': one body per set, fixed at setup), so it cannot take emitted "
                               "particles; emit into a set of fluid instead");
    core::EmitterSpec es;
    es.set = set_index[k];
    if (e.shape) {
      es.sites = sample_shape(*e.shape, scene.dimensions, scene.spacing);
      if (es.sites.empty())
        throw SceneError(at(scene, e.shape->pos) + "the emitter of set '" + set.name + "' has no site: its 'from' shape "
                         "holds no particle at particle_spacing " + std::to_string(scene.spacing) + " m");
    } else {
      es.source_set = set_index[size_t(index_of_set(scene, e.from_set))];
    }
    es.velocity = e.velocity;
    es.rate = e.rate;
    es.start = e.start;
    es.end = e.end;
    sim.add_emitter(std::move(es));
  }
}

double set_particle_bound(const SceneSpec& scene, const SetSpec& set) {
  double n = set.has_shape ? shape_particle_bound(set.shape, scene.dimensions, scene.spacing) : 0.0;
  if (!set.emit) return n;
  const EmitSpec& e = *set.emit;
  double sites = 0.0;
  if (e.shape) {
    sites = shape_particle_bound(*e.shape, scene.dimensions, scene.spacing);
  } else if (const int k = index_of_set(scene, e.from_set); k >= 0 && scene.sets[size_t(k)].has_shape) {
    sites = 2.0 * shape_particle_bound(scene.sets[size_t(k)].shape, scene.dimensions, scene.spacing);
  }
  const double duration = std::max(0.0, std::min(e.end, scene.end) - e.start);
  if (e.rate > 0.0) return n + e.rate * duration + sites;
  return n + sites * (norm(e.velocity) * duration / scene.spacing + 1.0);
}

}  // namespace usph::host
