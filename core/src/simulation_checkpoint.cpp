// Simulation: the state between steps as bytes (save_state) and a run restarted from them (restore), for the
// host's checkpoints. A restored run skips the setup stage: what setup computed lives in channels (saved here) or
// in behavior instances (saved through ABI 1.3 save_state), so the next step sees exactly what it would have seen.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "call.hpp"
#include "usph/state.hpp"

namespace usph::core {

namespace {
constexpr uint32_t core_state_version = 3;
constexpr const char* core_state_tag = "usph core state";

std::string plain(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
}  // namespace

std::string Simulation::save_state() const {
  if (!setup_done_) throw std::logic_error("save_state before setup");
  sdk::StateWriter w;
  w.put_string(core_state_tag);
  w.put(core_state_version);
  w.put(int32_t(settings_.dimensions));
  w.put(settings_.spacing);
  w.put(settings_.support_factor);
  w.put(store_.size());
  w.put(uint64_t(sets_.size()));
  for (const ParticleSet& s : sets_) {
    w.put_string(s.name);
    w.put(s.count);
  }
  // The clock and the step-size controller: the next step's dt follows from these and the state alone.
  w.put(time_);
  w.put(steps_);
  w.put(rejected_);
  w.put(attempts_);
  w.put(attempts_seen_);
  w.put(last_dt_);
  w.put(uint32_t(last_limit_));
  w.put(next_global_id_);
  w.put(stepping_seconds_);
  w.put(neighbor_seconds_);
  for (double s : stage_seconds_) w.put(s);
  w.put(uint64_t(pin_releases_.size()));
  for (const auto& [set, t] : pin_releases_) {
    w.put(int32_t(set));
    w.put(t);
  }
  // Emitters: what is due, where the round robin stands, what each has added.
  w.put(emitted_until_);
  w.put(uint64_t(emitters_.size()));
  for (const Emitter& e : emitters_) {
    w.put(e.pending);
    w.put(e.travelled);
    w.put(e.cursor);
    w.put(e.emitted);
  }
  w.put(uint64_t(store_.channel_count()));
  for (ChannelId k = 0; k < store_.channel_count(); ++k) {
    const Channel& ch = store_.channel(k);
    const ChannelSpec& sp = ch.spec();
    w.put_string(sp.name);
    w.put(uint32_t(sp.type));
    w.put(sp.components);
    w.put(uint8_t(sp.ragged));
    w.put(ch.elements());
    if (sp.ragged) w.put_vector(ch.offsets());
    w.put_bytes(ch.data(), uint64_t(ch.elements()) * sp.components * ch.element_bytes());
  }
  w.put(uint64_t(calls_.size()));
  for (const auto& cp : calls_) {
    const Call& c = *cp;
    w.put_string(c.desc->id);
    w.put_string(c.desc->version ? c.desc->version : "");
    // The dt a step's early stages see is the previous step's (abi.h, usph_pass_context.dt).
    w.put(c.ctx.dt);
    const bool saves = c.created && c.desc->save_state && c.desc->load_state;
    w.put(uint8_t(saves));
    if (!saves) continue;
    uint64_t size = 0;
    usph_status st = c.desc->save_state(c.instance, nullptr, 0, &size);
    std::string bytes;
    if (st == USPH_OK) {
      bytes.resize(size_t(size));
      st = c.desc->save_state(c.instance, bytes.data(), size, &size);
    }
    if (st != USPH_OK || size > bytes.size())
      throw PluginError(std::string("behavior '") + c.desc->id + "' (" + c.source +
                        ") could not save its instance state for a checkpoint (status " + std::to_string(st) + ")");
    w.put_bytes(bytes.data(), size);
  }
  return w.take();
}

std::string Simulation::unsaved_instances() const {
  std::string out;
  for (const auto& cp : calls_)
    if (cp->created && !(cp->desc->save_state && cp->desc->load_state))
      out += (out.empty() ? "" : ", ") + std::string(cp->desc->id) + " (" + cp->source + ")";
  return out;
}

void Simulation::restore(std::string_view bytes) {
  if (setup_done_) throw std::logic_error("restore after setup");
  prepare();
  plan_neighbors();
  sdk::StateReader r(bytes.data(), bytes.size());
  auto differs = [](const std::string& what) { throw SetupError("the checkpoint does not fit this scene: " + what); };
  try {
    if (r.get_string("the tag") != core_state_tag) differs("it does not hold a usph simulation state");
    if (const uint32_t v = r.get<uint32_t>("the version"); v != core_state_version)
      differs("its state version is " + std::to_string(v) + ", this build reads " + std::to_string(core_state_version));
    const int32_t dims = r.get<int32_t>("the dimensions");
    const double spacing = r.get<double>("the spacing"), factor = r.get<double>("the support factor");
    if (dims != settings_.dimensions) differs("it is " + std::to_string(dims) + "D, the scene " + std::to_string(settings_.dimensions) + "D");
    if (spacing != settings_.spacing) differs("its particle_spacing is " + plain(spacing) + " m, the scene's " + plain(settings_.spacing) + " m");
    if (factor != settings_.support_factor) differs("its support_factor is " + plain(factor) + ", the scene's " + plain(settings_.support_factor));
    const int32_t n = r.get<int32_t>("the particle count");
    const bool any_grows = std::any_of(sets_.begin(), sets_.end(), [](const ParticleSet& s) { return s.grows; });
    if (n != store_.size() && !any_grows) differs("it holds " + std::to_string(n) + " particles, the scene " + std::to_string(store_.size()));
    if (const uint64_t S = r.get<uint64_t>("the set count"); S != sets_.size())
      differs("it has " + std::to_string(S) + " sets, the scene " + std::to_string(sets_.size()));
    // A set an emitter fills may hold more than the scene starts it with; every other holds exactly that.
    int64_t total = 0;
    for (ParticleSet& s : sets_) {
      const std::string name = r.get_string("a set name");
      const int32_t count = r.get<int32_t>("a set's count");
      if (name != s.name) differs("it has set '" + name + "' where the scene has '" + s.name + "'");
      if (count != s.count && !(s.grows && count > s.count))
        differs("its set '" + name + "' holds " + std::to_string(count) + " particles, the scene's " + std::to_string(s.count));
      s.count = count;
      total += count;
    }
    if (total != n) differs("it holds " + std::to_string(n) + " particles, its sets " + std::to_string(total));
    // Every particle's position alone takes 24 bytes: a count the bytes cannot hold is damage, not a reason to allocate.
    if (n > store_.size() && uint64_t(n - store_.size()) > bytes.size() / 24)
      differs("it claims " + std::to_string(n) + " particles, more than its " + std::to_string(bytes.size()) + " bytes hold");
    if (n > store_.size()) store_.append(n - store_.size());
    time_ = r.get<double>("the time");
    steps_ = r.get<int64_t>("the step count");
    rejected_ = r.get<int64_t>("the rejected steps");
    attempts_ = r.get<uint64_t>("the recent attempts");
    attempts_seen_ = r.get<int32_t>("the recent attempt count");
    if (attempts_seen_ < 0 || attempts_seen_ > 64) differs("its recent attempt count " + std::to_string(attempts_seen_) + " is not 0-64");
    last_dt_ = r.get<double>("the last dt");
    const uint32_t limit = r.get<uint32_t>("the last dt limit");
    if (limit > uint32_t(DtLimit::emitter)) differs("its dt limit code " + std::to_string(limit) + " is unknown");
    last_limit_ = DtLimit(limit);
    next_global_id_ = r.get<int64_t>("the next global id");
    stepping_seconds_ = r.get<double>("the stepping time");
    neighbor_seconds_ = r.get<double>("the neighbor time");
    for (double& s : stage_seconds_) s = r.get<double>("the stage times");
    const uint64_t releases = r.get<uint64_t>("the pin releases");
    if (releases > pin_releases_.size()) differs("it has " + std::to_string(releases) + " pin releases still due, the scene " + std::to_string(pin_releases_.size()));
    pin_releases_.resize(size_t(releases));
    for (auto& [set, t] : pin_releases_) {
      set = r.get<int32_t>("a pin release");
      t = r.get<double>("a pin release");
      if (set < 0 || size_t(set) >= sets_.size()) differs("a pin release names set " + std::to_string(set));
    }
    emitted_until_ = r.get<double>("the emission time");
    if (const uint64_t E = r.get<uint64_t>("the emitter count"); E != emitters_.size())
      differs("it has " + std::to_string(E) + " emitters, the scene " + std::to_string(emitters_.size()));
    for (Emitter& e : emitters_) {
      e.pending = r.get<double>("an emitter's due count");
      e.travelled = r.get<double>("an emitter's layer distance");
      e.cursor = r.get<uint64_t>("an emitter's cursor");
      e.emitted = r.get<int64_t>("an emitter's count");
    }
    if (const uint64_t C = r.get<uint64_t>("the channel count"); C != uint64_t(store_.channel_count()))
      differs("it has " + std::to_string(C) + " channels, this run " + std::to_string(store_.channel_count()));
    for (ChannelId k = 0; k < store_.channel_count(); ++k) {
      Channel& ch = store_.channel(k);
      const ChannelSpec& sp = ch.spec();
      const std::string name = r.get_string("a channel name");
      const auto type = ChannelType(r.get<uint32_t>("a channel type"));
      const uint32_t comps = r.get<uint32_t>("a channel's components");
      const bool ragged = r.get<uint8_t>("a channel's layout") != 0;
      if (name != sp.name || type != sp.type || comps != sp.components || ragged != sp.ragged)
        differs("its channel " + std::to_string(k) + " is '" + name + "' (" + to_string(type) + " x" + std::to_string(comps) +
                (ragged ? ", ragged" : "") + "), this run's '" + sp.name + "' (" + to_string(sp.type) + " x" +
                std::to_string(sp.components) + (sp.ragged ? ", ragged" : "") + ")");
      const int64_t elements = r.get<int64_t>("a channel's length");
      std::vector<int32_t> offsets;
      if (ragged) {
        offsets = r.get_vector<int32_t>("a ragged channel's offsets");
        bool ok = offsets.size() == size_t(n) + 1 && offsets.front() == 0 && offsets.back() == elements;
        for (size_t i = 1; ok && i < offsets.size(); ++i) ok = offsets[i] >= offsets[i - 1];
        if (!ok) differs("the offsets of ragged channel '" + name + "' do not fit " + std::to_string(n) + " particles and " + std::to_string(elements) + " elements");
      } else if (elements != n) {
        differs("channel '" + name + "' has " + std::to_string(elements) + " elements for " + std::to_string(n) + " particles");
      }
      const auto [data, size] = r.get_block("a channel's values");
      if (elements < 0 || size != uint64_t(elements) * comps * ch.element_bytes())
        differs("channel '" + name + "' holds " + std::to_string(size) + " bytes for " + std::to_string(elements) + " elements");
      ch.assign(elements, std::move(offsets), data);
    }
    // Indices that the host and the plugins follow must point inside the store (found by fuzzing the restore).
    std::vector<int32_t> per_set(sets_.size(), 0);
    for (int32_t i = 0; i < n; ++i) {
      const int32_t s = store_.sets()[i];
      if (s < 0 || size_t(s) >= sets_.size()) differs("particle " + std::to_string(i) + " is of set " + std::to_string(s) + ", and the scene has " + std::to_string(sets_.size()) + " sets");
      ++per_set[size_t(s)];
    }
    // Between steps positions and velocities are finite (a step that makes them otherwise is rolled back).
    for (int a = 0; a < 3; ++a)
      for (int32_t i = 0; i < n; ++i)
        if (!std::isfinite(store_.x(a)[i]) || !std::isfinite(store_.v(a)[i]))
          differs("particle " + std::to_string(i) + " has a non-finite position or velocity");
    for (size_t s = 0; s < sets_.size(); ++s)
      if (per_set[s] != sets_[s].count) differs("set '" + sets_[s].name + "' holds " + std::to_string(per_set[s]) + " of its particles, not " + std::to_string(sets_[s].count));
    for (ChannelId k = 0; k < store_.channel_count(); ++k) {
      const Channel& ch = store_.channel(k);
      if (ch.spec().type != ChannelType::particle_index) continue;
      const int32_t* v = ch.ints();
      const int64_t values = ch.elements() * ch.spec().components;
      for (int64_t e = 0; e < values; ++e)
        if (v[e] >= n) differs("particle-index channel '" + ch.spec().name + "' holds index " + std::to_string(v[e]) + " of " + std::to_string(n) + " particles");
    }
    if (const uint64_t C = r.get<uint64_t>("the behavior count"); C != calls_.size())
      differs("it has " + std::to_string(C) + " behaviors, this run " + std::to_string(calls_.size()));
    for (auto& cp : calls_) {
      Call& c = *cp;
      const std::string id = r.get_string("a behavior id"), version = r.get_string("a behavior version");
      const std::string ours = c.desc->version ? c.desc->version : "";
      if (id != c.desc->id || version != ours)
        differs("it has behavior '" + id + "' " + version + " where this run has '" + c.desc->id + "' " + ours);
      c.ctx.dt = r.get<double>("a behavior's dt");
      if (r.get<uint8_t>("a behavior's state flag") == 0) continue;
      const auto [data, size] = r.get_block("a behavior's state");
      if (!c.created || !c.desc->load_state)
        differs("behavior '" + id + "' saved an instance state that this run's cannot load");
      const usph_status st = c.desc->load_state(c.instance, data, size);
      if (st != USPH_OK)
        throw PluginError(std::string("behavior '") + c.desc->id + "' (" + c.source +
                          ") refused its instance state from the checkpoint (status " + std::to_string(st) + ")");
    }
    r.expect_end("the simulation state");
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const SimulationError*>(&e)) throw;
    throw SetupError(std::string("the checkpoint's simulation state is damaged: ") + e.what());
  }
  refresh_views();
  build_clusters();
  setup_done_ = true;
  refresh_views();
}

}  // namespace usph::core
