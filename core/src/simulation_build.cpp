// Simulation: building, setup, channel allocation, blending of instances into per-particle views.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "call.hpp"

namespace usph::core {

const usph_host_api* make_engine_host_api();

const char* to_string(DtLimit l) {
  switch (l) {
    case DtLimit::scene_max: return "scene max_dt";
    case DtLimit::frame: return "frame time";
    case DtLimit::cfl: return "CFL";
    case DtLimit::force: return "force";
    case DtLimit::behavior: return "behavior max_dt";
    case DtLimit::retry: return "retry";
    case DtLimit::emitter: return "emitter";
  }
  return "?";
}

namespace {
const char* pass_kind_name(uint32_t k) {
  return k == USPH_PASS_PAIR ? "pair" : k == USPH_PASS_CLUSTER ? "cluster" : "particle";
}
}  // namespace

Simulation::Simulation(SimulationSettings settings)
    : settings_(settings), failure_(std::make_unique<Failure>()), producer_(std::make_unique<Producer>()) {
  if (settings_.dimensions != 2 && settings_.dimensions != 3)
    throw std::invalid_argument("dimensions must be 2 or 3");
  if (!(settings_.spacing > 0.0)) throw std::invalid_argument("particle spacing must be > 0");
  if (!(settings_.min_dt > 0.0) || !(settings_.max_dt >= settings_.min_dt))
    throw std::invalid_argument("need 0 < min_dt <= max_dt");
  store_.share_scratch(&scratch_);
}

Simulation::~Simulation() {
  // Teardown order: instances before descriptors and libraries (which outlive the simulation).
  for (auto& c : calls_)
    if (c->created && c->desc->destroy) c->desc->destroy(c->instance);
}

int Simulation::add_set(const std::string& name, bool boundary, double material_density) {
  ParticleSet s;
  s.name = name;
  s.boundary = boundary;
  s.material_density = material_density;
  sets_.push_back(std::move(s));
  return int(sets_.size()) - 1;
}

int Simulation::add_behavior(const usph_behavior_desc* desc, const std::string& source) {
  for (size_t i = 0; i < calls_.size(); ++i)
    if (calls_[i]->desc == desc) return int(i);
  auto c = std::make_unique<Call>();
  c->desc = desc;
  c->source = source;
  for (uint32_t p = 0; p < desc->pass_count; ++p) {
    // Only pair passes after setup make the host build lists every step; setup has every particle's list anyway.
    if (desc->passes[p].kind == USPH_PASS_PAIR && desc->passes[p].stage != USPH_STAGE_SETUP) c->has_pair = true;
    if (desc->passes[p].kind == USPH_PASS_PAIR && desc->passes[p].stage == USPH_STAGE_SETUP) c->setup_lists = true;
    if (desc->passes[p].kind == USPH_PASS_CLUSTER) c->has_cluster = true;
  }
  if (desc->stage_hook && (desc->hook_stages & 1u << USPH_STAGE_SETUP)) c->setup_lists = true;
  for (uint32_t k = 0; k < desc->property_count; ++k)
    if (std::string(desc->properties[k].name) == "rest_density") c->rest_density_property = int(k);
  calls_.push_back(std::move(c));
  return int(calls_.size()) - 1;
}

int Simulation::add_instance(const std::string& name, int call, std::vector<std::array<double, 3>> values) {
  if (values.size() != calls_.at(size_t(call))->desc->property_count)
    throw std::invalid_argument("instance '" + name + "': wrong number of property values");
  // ABI 1.6's set_instances has a bit per instance of a behavior.
  if (calls_[size_t(call)]->instances.size() >= 64)
    throw std::invalid_argument("instance '" + name + "': a behavior can have at most 64 instances");
  instances_.push_back(BehaviorInstance{name, call, std::move(values)});
  calls_[size_t(call)]->instances.push_back(int(instances_.size()) - 1);
  return int(instances_.size()) - 1;
}

void Simulation::use(int set, int instance, double weight, std::optional<Track> track) {
  // The ABI promises every behavior a weight of 0 on static boundary particles (abi.h, usph_pass_context.weight).
  if (sets_.at(size_t(set)).boundary)
    throw std::invalid_argument("set '" + sets_[size_t(set)].name + "' is a static boundary and takes no behaviors");
  sets_.at(size_t(set)).uses.push_back(ParticleSet::Use{instance, weight, std::move(track)});
}

void Simulation::set_property_track(int instance, uint32_t property, Track track) {
  BehaviorInstance& inst = instances_.at(size_t(instance));
  if (property >= inst.values.size()) throw std::invalid_argument("property index out of range");
  inst.tracks.resize(inst.values.size());
  inst.tracks[property] = std::move(track);
}

void Simulation::add_particles(int set, const std::vector<std::array<double, 3>>& positions,
                               const std::array<double, 3>& velocity) {
  add_particles(set, positions, std::vector<std::array<double, 3>>(positions.size(), velocity), {});
}

void Simulation::add_particles(int set, const std::vector<std::array<double, 3>>& positions,
                               const std::vector<std::array<double, 3>>& velocities,
                               const std::vector<uint8_t>& pinned) {
  if (setup_done_) throw std::logic_error("add_particles after setup");
  if (velocities.size() != positions.size() || (!pinned.empty() && pinned.size() != positions.size()))
    throw std::invalid_argument("add_particles: one velocity (and pin flag) per particle");
  const int32_t first = store_.append(int32_t(positions.size()));
  if (sets_.at(size_t(set)).count == 0) sets_[size_t(set)].first_id = next_global_id_;
  for (size_t k = 0; k < positions.size(); ++k) {
    const size_t i = size_t(first) + k;
    const bool pin = !pinned.empty() && pinned[k];
    for (int a = 0; a < 3; ++a) {
      store_.x(a)[i] = a < settings_.dimensions ? positions[k][size_t(a)] : 0.0;
      store_.v(a)[i] = a < settings_.dimensions && !pin ? velocities[k][size_t(a)] : 0.0;
    }
    store_.sets()[i] = set;
    store_.ids()[i] = next_global_id_++;
    store_.pins()[i] = pin ? int32_t(pinned[k]) : 0;
  }
  sets_.at(size_t(set)).count += int32_t(positions.size());
}

void Simulation::set_interaction(int a, int b, bool allow) {
  if (!allow) mask_overrides_off_.emplace_back(a, b);
}

namespace {
ChannelSpec channel_spec(const usph_channel_desc& cd) {
  ChannelSpec s;
  s.name = cd.name;
  s.doc = cd.doc ? cd.doc : "";
  s.unit = cd.unit ? cd.unit : "";
  s.type = ChannelType(cd.type);
  s.components = cd.components;
  s.persistent = (cd.flags & USPH_CHANNEL_PERSISTENT) != 0;
  s.ragged = (cd.flags & USPH_CHANNEL_RAGGED) != 0;
  s.output = (cd.flags & USPH_CHANNEL_NO_OUTPUT) == 0;
  s.default_value = cd.default_value;
  return s;
}
}  // namespace

ChannelId Simulation::add_plugin_channel(const Call& c, const usph_channel_desc& cd) {
  const ChannelSpec s = channel_spec(cd);
  if (const std::string why = reserved_channel_reason(s.name); !why.empty())
    throw PluginError(std::string("behavior '") + c.desc->id + "' (" + c.source + ") declares channel " + why);
  try {
    return store_.add_channel(s);
  } catch (const std::invalid_argument& e) {
    throw PluginError(std::string("behavior '") + c.desc->id + "' (" + c.source + "): " + e.what());
  }
}

// Every channel but those on request (ABI 1.7), which wait for allocate_requested_channels (-1 until then).
void Simulation::allocate_channels() {
  for (auto& c : calls_) {
    const usph_behavior_desc& d = *c->desc;
    c->channel_ids.assign(d.channel_count, -1);
    for (uint32_t k = 0; k < d.channel_count; ++k)
      if (!(d.channels[k].flags & USPH_CHANNEL_ON_REQUEST)) c->channel_ids[k] = add_plugin_channel(*c, d.channels[k]);
    c->contexts.assign(size_t(d.pass_count) + 1, HostContext{});
    for (size_t p = 0; p <= d.pass_count; ++p) {
      c->contexts[p].sim = this;
      c->contexts[p].call = int(&c - calls_.data());
      c->contexts[p].pass = p < d.pass_count ? int(p) : -1;
    }
  }
}

usph_instance_info Simulation::instance_info(const Call& c, InstanceInfoStorage& store, const std::string& name) const {
  store.properties.resize(c.uniform_values.size());
  store.varies.resize(c.uniform_values.size());
  for (size_t k = 0; k < c.uniform_values.size(); ++k) {
    store.properties[k] = c.uniform_values[k].data();
    store.varies[k] = c.property_channels[k] >= 0 ? 1 : 0;
  }
  usph_instance_info info{};
  info.struct_size = sizeof(info);
  info.dimensions = uint32_t(settings_.dimensions);
  info.spacing = settings_.spacing;
  info.support = support();
  info.properties = store.properties.data();
  info.instance_name = name.c_str();
  info.property_varies = store.varies.data();
  return info;
}

// ABI 1.7: the channels on request that an instance which can be active asks for, once its uniform values are
// known; then an unrequested one that exists anyway (another behavior's channel of the same name) is shared.
void Simulation::allocate_requested_channels() {
  for (auto& cp : calls_) {
    Call& c = *cp;
    const usph_behavior_desc& d = *c.desc;
    if (!c.potentially_active || !d.channel_requests) continue;
    uint64_t asked = 0;
    // The loader refuses the flag past entry 64; a descriptor handed in directly is held to that here.
    for (uint32_t k = 0; k < d.channel_count && k < 64; ++k)
      if (d.channels[k].flags & USPH_CHANNEL_ON_REQUEST) asked |= uint64_t(1) << k;
    if (!asked) continue;
    InstanceInfoStorage props;
    const std::string name = instances_[size_t(c.instances.front())].name;
    const usph_instance_info info = instance_info(c, props, name);
    asked &= d.channel_requests(&info);
    for (uint32_t k = 0; k < d.channel_count && k < 64; ++k)
      if (asked & (uint64_t(1) << k)) c.channel_ids[k] = add_plugin_channel(c, d.channels[k]);
  }
  for (auto& cp : calls_)
    for (uint32_t k = 0; k < cp->desc->channel_count; ++k)
      if (cp->channel_ids[k] < 0 && store_.find(cp->desc->channels[k].name))
        cp->channel_ids[k] = add_plugin_channel(*cp, cp->desc->channels[k]);
}

void Simulation::create_instances() {
  for (auto& cp : calls_) {
    Call& c = *cp;
    if (!c.potentially_active || !c.desc->create) continue;
    InstanceInfoStorage props;
    const std::string name = instances_[size_t(c.instances.front())].name;
    const usph_instance_info info = instance_info(c, props, name);
    const usph_status st = c.desc->create(&info, &c.instance);
    if (st != USPH_OK)
      throw PluginError(std::string("behavior '") + c.desc->id + "' (" + c.source + ") could not create its instance '" +
                        name + "' (status " + std::to_string(st) + ")" +
                        (c.contexts.back().last_error.empty() ? "" : ": " + c.contexts.back().last_error));
    c.created = true;
  }
}

void Simulation::prepare() {
  if (prepared_) return;
  if (store_.size() == 0) throw SimulationError("the scene has no particles");
  allocate_channels();
  if (!kinematics_.empty()) {
    ChannelSpec o;
    o.name = "kinematic_origin";
    o.doc = "where a kinematic particle was at setup: its motion maps this point";
    o.unit = "m";
    o.components = 3;
    o.output = false;
    kinematic_origin_ = store_.add_channel(o);
  }
  plan_blend();
  evaluate_blend(true);
  allocate_requested_channels();
  create_instances();
  prepared_ = true;
}

void Simulation::setup() {
  if (setup_done_) throw std::logic_error("setup called twice");
  prepare();
  plan_neighbors();

  // Canonical order by position (global id breaks exact ties), so that neighbor order and every sum are the
  // same whatever order the particles were given in.
  std::vector<int32_t> order(size_t(store_.size()));
  std::iota(order.begin(), order.end(), 0);
  const double* px[3] = {store_.x(0), store_.x(1), store_.x(2)};
  const int64_t* ids = store_.ids();
  std::sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
    for (int k = 2; k >= 0; --k)
      if (px[k][a] != px[k][b]) return px[k][a] < px[k][b];
    return ids[a] < ids[b];
  });
  store_.permute(order);
  if (kinematic_origin_ >= 0) {
    Channel& o = store_.channel(kinematic_origin_);
    for (int32_t i = 0; i < store_.size(); ++i)
      for (uint32_t a = 0; a < 3; ++a) o.reals(a)[i] = store_.x(int(a))[i];
    apply_kinematics(time_);
  }

  if (grid_) sort_and_build(true);
  refresh_views();
  build_clusters();
  run_stage(USPH_STAGE_SETUP);
  compute_initial_state();
  setup_done_ = true;
  // Without per-step lists, the setup lists go out of view (pair-pass contract item 3: outside setup, empty).
  refresh_views();
}

void Simulation::plan_neighbors() {
  set_is_boundary_.assign(sets_.size(), 0);
  for (size_t s = 0; s < sets_.size(); ++s) set_is_boundary_[s] = sets_[s].boundary ? 1 : 0;

  // Rows: a set gets neighbor lists only when a behavior it uses has a pair pass; boundaries only in setup, or
  // (ABI 1.5 boundary_lists) against the sets that can carry a behavior asking for them.
  const int S = int(sets_.size());
  mask_ = InteractionMask(S);
  setup_mask_ = InteractionMask(S);
  for (int a = 0; a < S; ++a) {
    bool pair = false;
    for (auto& cp : calls_)
      if (cp->potentially_active && cp->has_pair && cp->set_potential[size_t(a)]) pair = true;
    if (pair) needs_neighbors_ = true;
    for (int b = 0; b < S; ++b) {
      mask_.set(a, b, pair && !sets_[size_t(a)].boundary);
      setup_mask_.set(a, b, true);
    }
  }
  for (auto& cp : calls_) {
    if (!cp->potentially_active || !cp->has_pair || !cp->desc->boundary_lists) continue;
    for (int a = 0; a < S; ++a)
      for (int b = 0; b < S; ++b)
        if (sets_[size_t(a)].boundary && !sets_[size_t(b)].boundary && cp->set_potential[size_t(b)])
          mask_.set(a, b, true);
  }
  for (auto [a, b] : mask_overrides_off_) {
    mask_.set(a, b, false);
    setup_mask_.set(a, b, false);
  }
  bool any_pair = false, any_setup_lists = false;
  for (auto& cp : calls_) {
    any_pair |= cp->potentially_active && cp->has_pair;
    any_setup_lists |= cp->potentially_active && cp->setup_lists;
  }
  needs_neighbors_ = needs_neighbors_ && any_pair;
  plan_wide_lists();
  if (any_pair || any_setup_lists) {
    GridSettings gs;
    gs.dimensions = settings_.dimensions;
    gs.support = support();
    gs.period_min = settings_.period_min;
    gs.period_length = settings_.period_length;
    try {
      grid_ = std::make_unique<NeighborGrid>(gs);
      grid_->share_scratch(&scratch_);
    } catch (const std::invalid_argument& e) {
      throw SetupError(e.what());
    }
  }
}

// Wide lists (ABI 1.4): pairs of a particle of a set that can carry the behavior and one of a set that cannot,
// neither a boundary, whatever interacts_with says (control particles are kept out of the fluid's own lists by it).
void Simulation::plan_wide_lists() {
  const int S = int(sets_.size());
  for (auto& cp : calls_) {
    Call& c = *cp;
    c.wide_support = 0.0;
    if (!c.potentially_active || !(c.desc->wide_support_factor > 0.0)) continue;
    c.wide_support = c.desc->wide_support_factor * support();
    c.wide_mask = InteractionMask(S);
    for (int a = 0; a < S; ++a)
      for (int b = 0; b < S; ++b)
        c.wide_mask.set(a, b, c.set_potential[size_t(a)] != c.set_potential[size_t(b)] && !sets_[size_t(a)].boundary &&
                                  !sets_[size_t(b)].boundary);
    needs_neighbors_ = true;
    const int reach = int(std::ceil(c.desc->wide_support_factor - 1e-12));
    for (int a = 0; a < settings_.dimensions; ++a) {
      const double L = settings_.period_length[size_t(a)];
      if (L > 0.0 && L < double(2 * reach + 1) * support())
        throw SetupError(std::string("behavior '") + c.desc->id + "' gathers over " + std::to_string(c.wide_support) +
                         " m (its wide list), which needs a periodic axis of at least " +
                         std::to_string(double(2 * reach + 1) * support()) + " m; axis " + std::string(1, char('x' + a)) +
                         " is " + std::to_string(L) + " m");
    }
  }
}

void Simulation::compute_initial_state() {
  // The state a first frame shows: this step's lists, then the stages up to state (the first step redoes them).
  if (needs_neighbors_) {
    sort_and_build(false);
    refresh_views();
    build_clusters();
    refresh_views();
  }
  failure_->failed = false;
  if (timeline_dynamic_) evaluate_blend(false);
  run_stage(USPH_STAGE_BEGIN);
  run_stage(USPH_STAGE_DENSITY);
  run_stage(USPH_STAGE_STATE);
  if (failure_->failed) throw PluginError(failure_text());
}

double Simulation::mean_neighbors() const {
  // No lists yet: a run resumed from a checkpoint whose behaviors list neighbors only in setup.
  if (!grid_ || grid_->offsets().size() < size_t(store_.size()) + 1) return 0.0;
  int64_t listed = 0;
  const int32_t* off = grid_->offsets().data();
  for (int32_t i = 0; i < store_.size(); ++i)
    if (off[i + 1] > off[i]) ++listed;
  return listed ? double(grid_->pair_count()) / double(listed) : 0.0;
}

std::string Simulation::behavior_summaries() const {
  std::string out;
  for (const auto& c : calls_) {
    if (!c->created || !c->desc->summary) continue;
    char buf[512] = {0};
    if (c->desc->summary(c->instance, buf, sizeof buf) != USPH_OK) continue;
    buf[sizeof buf - 1] = 0;
    if (buf[0]) out += std::string(out.empty() ? "" : "; ") + c->desc->id + ": " + buf;
  }
  return out;
}

int Simulation::pair_passes_per_step() const {
  int n = 0;
  for (auto& c : calls_)
    if (c->potentially_active)
      for (uint32_t p = 0; p < c->desc->pass_count; ++p)
        if (c->desc->passes[p].kind == USPH_PASS_PAIR && c->desc->passes[p].stage != USPH_STAGE_SETUP) ++n;
  return n;
}

std::string Simulation::active_behaviors(int set) const {
  std::string out;
  for (const auto& u : sets_.at(size_t(set)).uses) {
    if (!u.track && !(u.weight > 0.0)) continue;
    const BehaviorInstance& inst = instances_[size_t(u.instance)];
    if (!out.empty()) out += ", ";
    out += inst.name + " (" + calls_[size_t(inst.call)]->desc->id + ")";
  }
  return out.empty() ? "none" : out;
}

std::string Simulation::describe_plan() const {
  std::ostringstream os;
  os << "plan: " << settings_.dimensions << "D, " << store_.size() << " particles, spacing " << settings_.spacing
     << " m, support " << support() << " m\n";
  for (size_t s = 0; s < sets_.size(); ++s)
    os << "  set " << sets_[s].name << ": " << sets_[s].count << " particles" << (sets_[s].boundary ? ", boundary" : "")
       << "; behaviors: " << active_behaviors(int(s)) << "\n";
  for (const Emitter& e : emitters_) {
    const EmitterSpec& sp = e.spec;
    os << "  emitter: into set " << sets_[size_t(sp.set)].name << ", from "
       << (sp.source_set >= 0 ? "the surface of set " + sets_[size_t(sp.source_set)].name
                              : std::to_string(sp.sites.size()) + " sites")
       << ", ";
    if (sp.rate > 0.0) os << sp.rate << " particles/s";
    else os << "a layer every d / |v|";
    os << ", from " << sp.start << " s";
    if (std::isfinite(sp.end)) os << " to " << sp.end << " s";
    os << "\n";
  }
  for (uint32_t st = 0; st < USPH_STAGE_COUNT; ++st) {
    std::string line;
    if (st == USPH_STAGE_NEIGHBORS) {
      line = needs_neighbors_ ? "host Morton sort + CSR neighbor lists" : "";
    } else {
      for (auto& c : calls_) {
        if (!c->potentially_active) continue;
        if (c->desc->stage_hook && (c->desc->hook_stages >> st) & 1u) line += std::string(line.empty() ? "" : ", ") + c->desc->id + ":hook";
        for (uint32_t p = 0; p < c->desc->pass_count; ++p)
          if (c->desc->passes[p].stage == st)
            line += std::string(line.empty() ? "" : ", ") + c->desc->id + "." + c->desc->passes[p].name + " (" +
                    pass_kind_name(c->desc->passes[p].kind) +
                    ((c->desc->passes[p].flags & USPH_PASS_ON_DEMAND) ? ", on demand" : "") + ")";
      }
      if (st == USPH_STAGE_INTEGRATE) line = "host symplectic Euler" + std::string(line.empty() ? "" : ", ") + line;
    }
    if (!line.empty()) os << "  stage " << stage_label(st) << ": " << line << "\n";
  }
  for (auto& c : calls_)
    if (!c->potentially_active) os << "  skipped (zero weight everywhere): " << c->desc->id << "\n";
  os << describe_timeline();
  os << "  channels:";
  for (ChannelId k = 0; k < store_.channel_count(); ++k) {
    const ChannelSpec& s = store_.channel(k).spec();
    os << " " << s.name;
    if (s.components > 1) os << "[" << s.components << "]";
    if (s.ragged) os << "(ragged)";
  }
  os << "\n";
  return os.str();
}

}  // namespace usph::core
