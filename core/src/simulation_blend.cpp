// Simulation: the timeline (Lenaerts & Dutre 2009, sec. 3.1-3.3). Each behavior instance used by a set has a
// weight (constant or keyframed); instances of one plugin behavior merge into one call whose weight is their sum
// (clamped to 1) and whose properties are their weight-averaged values. The blend is evaluated per set when
// every track is time-driven (then broadcast to particles), per particle when a track follows a channel.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "call.hpp"

namespace usph::core {

namespace {
// Equal, with NaN (an absent derived property) equal to NaN.
bool same_values(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  for (size_t i = 0; i < 3; ++i)
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
  return true;
}
bool track_can_be_positive(const Track& t) {
  for (const auto& k : t.keys)
    if (k.second > 0.0) return true;
  return false;
}
}  // namespace

double Simulation::use_weight(const ParticleSet::Use& u, int32_t i) const {
  if (!u.track) return u.weight;
  const Track& t = *u.track;
  const double x = t.time_driven() ? time_ : store_.channel(t.channel).reals()[i];
  return std::clamp(t.evaluate(x), 0.0, 1.0);
}

double Simulation::instance_value(const BehaviorInstance& inst, uint32_t k, int comp, int32_t i) const {
  if (k < inst.tracks.size() && inst.tracks[k] && comp == 0) {
    const Track& t = *inst.tracks[k];
    return t.evaluate(t.time_driven() ? time_ : store_.channel(t.channel).reals()[i]);
  }
  return inst.values[k][size_t(comp)];
}

void Simulation::plan_blend() {
  // Resolve channel drivers now that every plugin channel exists.
  auto resolve = [&](Track& t, const std::string& what) {
    if (t.time_driven()) return;
    const auto id = store_.find(t.driver);
    if (!id)
      for (const auto& cp : calls_)
        for (uint32_t k = 0; k < cp->desc->channel_count; ++k)
          if ((cp->desc->channels[k].flags & USPH_CHANNEL_ON_REQUEST) && t.driver == cp->desc->channels[k].name)
            throw SetupError(t.origin + what + ": driver '" + t.driver + "' is a channel that behavior '" +
                             cp->desc->id + "' allocates only on request (USPH_CHANNEL_ON_REQUEST), which cannot "
                             "drive a track");
    if (!id || store_.channel(*id).spec().type != ChannelType::real || store_.channel(*id).spec().components != 1 ||
        store_.channel(*id).spec().ragged) {
      std::string names;
      for (ChannelId k = 0; k < store_.channel_count(); ++k) {
        const ChannelSpec& cs = store_.channel(k).spec();
        if (cs.type == ChannelType::real && cs.components == 1 && !cs.ragged) names += (names.empty() ? "" : ", ") + cs.name;
      }
      throw SetupError(t.origin + what + ": driver '" + t.driver +
                            "' is not a scalar real channel (expected time or one of: " + names + ")");
    }
    t.channel = *id;
  };
  for (auto& set : sets_)
    for (auto& u : set.uses)
      if (u.track) resolve(*u.track, "weight of '" + instances_[size_t(u.instance)].name + "' in set '" + set.name + "'");
  for (auto& inst : instances_)
    for (size_t k = 0; k < inst.tracks.size(); ++k)
      if (inst.tracks[k])
        resolve(*inst.tracks[k], "property '" + std::string(calls_[size_t(inst.call)]->desc->properties[k].name) +
                                     "' of '" + inst.name + "'");
  for (size_t ci = 0; ci < calls_.size(); ++ci) {
    Call& c = *calls_[ci];
    const uint32_t P = c.desc->property_count;
    c.set_potential.assign(sets_.size(), 0);
    c.set_instances.assign(sets_.size(), 0);
    c.property_dynamic.assign(P, 0);
    c.dynamic = c.per_particle = c.potentially_active = false;
    for (size_t s = 0; s < sets_.size(); ++s)
      for (const auto& u : sets_[s].uses) {
        const BehaviorInstance& inst = instances_[size_t(u.instance)];
        if (inst.call != int(ci)) continue;
        if (u.track) {
          c.dynamic = true;
          c.per_particle |= !u.track->time_driven();
        }
        const bool can = u.track ? track_can_be_positive(*u.track) : u.weight > 0.0;
        if (can && sets_[s].populated()) c.set_potential[s] = 1, c.potentially_active = true;
        const auto bit = std::find(c.instances.begin(), c.instances.end(), u.instance) - c.instances.begin();
        if (can && bit < 64) c.set_instances[s] |= uint64_t(1) << bit;
      }
    for (int ii : c.instances) {
      const BehaviorInstance& inst = instances_[size_t(ii)];
      for (size_t k = 0; k < inst.tracks.size(); ++k)
        if (inst.tracks[k]) {
          c.dynamic = true;
          c.per_particle |= !inst.tracks[k]->time_driven();
          c.property_dynamic[k] = 1;
          if (c.rest_density_property == int(k)) mass_follows_rest_density_ = true;
        }
    }
    timeline_dynamic_ = timeline_dynamic_ || c.dynamic;
  }
}

// Per particle: the weight and weight-averaged properties over the call's instances used by the particle's set.
void Simulation::blend_per_particle(Call& c) {
  const int32_t n = store_.size();
  const int32_t* set_of = store_.sets();
  const uint32_t P = c.desc->property_count;
  double* w = store_.channel(c.weight_channel).reals();
  bool any = false;
  std::vector<double> acc_storage(size_t(P) * 3);
  for (int32_t i = 0; i < n; ++i) {
    const ParticleSet& set = sets_[size_t(set_of[i])];
    double wsum = 0.0;
    std::fill(acc_storage.begin(), acc_storage.end(), 0.0);
    auto acc = [&](uint32_t k) { return acc_storage.data() + size_t(k) * 3; };
    for (const auto& u : set.uses) {
      const BehaviorInstance& inst = instances_[size_t(u.instance)];
      if (calls_[size_t(inst.call)].get() != &c) continue;
      const double wu = use_weight(u, i);
      if (!(wu > 0.0)) continue;
      wsum += wu;
      for (uint32_t k = 0; k < P; ++k)
        if (c.property_channels[k] >= 0)
          for (uint32_t comp = 0; comp < store_.channel(c.property_channels[k]).spec().components; ++comp)
            acc(k)[comp] += wu * instance_value(inst, k, int(comp), i);
    }
    w[i] = std::min(1.0, wsum);
    any = any || wsum > 0.0;
    if (!(wsum > 0.0)) continue;
    for (uint32_t k = 0; k < P; ++k)
      if (c.property_channels[k] >= 0) {
        Channel& ch = store_.channel(c.property_channels[k]);
        for (uint32_t comp = 0; comp < ch.spec().components; ++comp) ch.reals(comp)[i] = acc(k)[comp] / wsum;
      }
  }
  c.active = any;
}

void Simulation::evaluate_blend(bool first, int32_t grown_from) {
  const size_t S = sets_.size();
  const int32_t n = store_.size();
  const int32_t* set_of = store_.sets();
  for (size_t ci = 0; ci < calls_.size(); ++ci) {
    Call& c = *calls_[ci];
    if (!first && !c.dynamic && grown_from < 0) continue;
    const uint32_t P = c.desc->property_count;
    // Set-level blend at the current time (channel-driven tracks are evaluated per particle below).
    c.set_weight.assign(S, 0.0);
    c.set_values.assign(S, std::vector<std::array<double, 3>>(P, {0.0, 0.0, 0.0}));
    for (size_t s = 0; s < S; ++s) {
      double wsum = 0.0;
      std::vector<std::array<double, 3>> acc(P, {0.0, 0.0, 0.0});
      for (const auto& u : sets_[s].uses) {
        const BehaviorInstance& inst = instances_[size_t(u.instance)];
        if (inst.call != int(ci)) continue;
        const double wu = (u.track && !u.track->time_driven()) ? 1.0 : use_weight(u, 0);
        if (!(wu > 0.0)) continue;
        wsum += wu;
        for (uint32_t k = 0; k < P; ++k)
          for (int a = 0; a < 3; ++a)
            acc[k][size_t(a)] += wu * ((k < inst.tracks.size() && inst.tracks[k] && !inst.tracks[k]->time_driven())
                                           ? inst.values[k][size_t(a)]
                                           : instance_value(inst, k, a, 0));
      }
      c.set_weight[s] = std::min(1.0, wsum);
      if (wsum > 0.0)
        for (uint32_t k = 0; k < P; ++k)
          for (int a = 0; a < 3; ++a) c.set_values[s][k][size_t(a)] = acc[k][size_t(a)] / wsum;
    }
    int first_active = -1;
    c.active = false;
    for (size_t s = 0; s < S; ++s)
      if (sets_[s].populated() && c.set_weight[s] > 0.0) {
        c.active = true;
        if (first_active < 0) first_active = int(s);
      }
    if (first) {
      // Storage decisions, once: a uniform weight or property is stored once (stride 0), otherwise per particle.
      bool weight_uniform = !c.dynamic;
      double w0 = -1.0;
      for (size_t s = 0; s < S; ++s) {
        if (!sets_[s].populated()) continue;
        if (w0 < 0.0) w0 = c.set_weight[s];
        if (c.set_weight[s] != w0) weight_uniform = false;
      }
      c.uniform_weight = w0 < 0.0 ? 0.0 : w0;
      if (!weight_uniform) {
        ChannelSpec ws;
        ws.name = std::string("weight.") + c.desc->id;
        ws.doc = std::string("blended weight of behavior ") + c.desc->id;
        ws.unit = "1";
        c.weight_channel = store_.add_channel(ws);
      }
      c.uniform_values.assign(P, {0.0, 0.0, 0.0});
      c.property_channels.assign(P, -1);
      const int ref = first_active >= 0 ? first_active : 0;
      for (uint32_t k = 0; k < P; ++k) {
        c.uniform_values[k] = S ? c.set_values[size_t(ref)][k] : std::array<double, 3>{0, 0, 0};
        bool uniform = !c.property_dynamic[k];
        for (size_t s = 0; s < S; ++s)
          if (sets_[s].populated() && c.set_potential[s] && !same_values(c.set_values[s][k], c.uniform_values[k]))
            uniform = false;
        // Per-particle blending needs every property per particle whose instances differ.
        if (c.per_particle && c.instances.size() > 1) {
          const auto& v0 = instances_[size_t(c.instances.front())].values[k];
          for (int ii : c.instances)
            if (!same_values(instances_[size_t(ii)].values[k], v0)) uniform = false;
        }
        if (uniform) continue;
        const usph_property_desc& pd = c.desc->properties[k];
        ChannelSpec ps;
        ps.name = std::string(c.desc->id) + "." + pd.name;
        ps.doc = std::string("blended property ") + pd.name;
        ps.unit = pd.unit ? pd.unit : "";
        ps.components = pd.type == USPH_PROP_VEC3 ? 3 : 1;
        ps.output = c.dynamic;
        c.property_channels[k] = store_.add_channel(ps);
      }
    } else if (first_active >= 0) {
      for (uint32_t k = 0; k < P; ++k)
        if (c.property_channels[k] < 0) c.uniform_values[k] = c.set_values[size_t(first_active)][k];
    }
    if (c.per_particle) {
      blend_per_particle(c);
      continue;
    }
    if (c.weight_channel >= 0) {
      double* w = store_.channel(c.weight_channel).reals();
      for (int32_t i = 0; i < n; ++i) w[i] = c.set_weight[size_t(set_of[i])];
    }
    for (uint32_t k = 0; k < P; ++k) {
      if (c.property_channels[k] < 0) continue;
      Channel& ch = store_.channel(c.property_channels[k]);
      for (uint32_t comp = 0; comp < ch.spec().components; ++comp) {
        double* v = ch.reals(comp);
        for (int32_t i = 0; i < n; ++i) v[i] = c.set_values[size_t(set_of[i])][k][comp];
      }
    }
  }
  if (!first && !mass_follows_rest_density_ && !timeline_dynamic_ && grown_from < 0) return;
  // Rest density per particle: weighted over behaviors that declare rest_density. Mass follows it at setup,
  // and every step when a rest density is keyframed (a fluid that becomes denser gains mass at fixed volume).
  const double volume = std::pow(settings_.spacing, settings_.dimensions);
  double* rho0 = store_.channel(store_.rest_density).reals();
  double* m = store_.channel(store_.mass).reals();
  for (int32_t i = 0; i < n; ++i) {
    const size_t s = size_t(set_of[i]);
    double wsum = 0.0, acc = 0.0;
    for (auto& cp : calls_) {
      if (cp->rest_density_property < 0) continue;
      const uint32_t k = uint32_t(cp->rest_density_property);
      const double w = cp->weight_channel >= 0 ? store_.channel(cp->weight_channel).reals()[i] : cp->set_weight[s];
      if (!(w > 0.0)) continue;
      const double v = cp->property_channels[k] >= 0 ? store_.channel(cp->property_channels[k]).reals()[i]
                                                     : cp->uniform_values[k][0];
      wsum += w;
      acc += w * v;
    }
    rho0[i] = wsum > 0.0 ? acc / wsum : std::nan("");
    if (first || mass_follows_rest_density_ || (grown_from >= 0 && i >= grown_from))
      m[i] = (std::isfinite(rho0[i]) ? rho0[i] : sets_[s].material_density) * volume;
  }
}

std::string Simulation::describe_timeline() const {
  std::ostringstream os;
  for (const auto& set : sets_)
    for (const auto& u : set.uses) {
      const BehaviorInstance& inst = instances_[size_t(u.instance)];
      if (u.track)
        os << "  timeline: set " << set.name << ", " << inst.name << " weight " << u.track->describe() << "; active "
           << u.track->active_ranges() << "\n";
    }
  for (const auto& inst : instances_)
    for (size_t k = 0; k < inst.tracks.size(); ++k)
      if (inst.tracks[k])
        os << "  timeline: " << inst.name << "." << calls_[size_t(inst.call)]->desc->properties[k].name << " "
           << inst.tracks[k]->describe() << "\n";
  return os.str();
}

const char* Simulation::behavior_id(int call) const { return calls_.at(size_t(call))->desc->id; }

double Simulation::weight_of(int call, int32_t i) const {
  const Call& c = *calls_.at(size_t(call));
  if (!c.active) return 0.0;
  return c.weight_channel >= 0 ? store_.channel(c.weight_channel).reals()[i] : c.uniform_weight;
}

}  // namespace usph::core
