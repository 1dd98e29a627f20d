// Simulation: what each behavior's kernels see, the pass context (built-in arrays, lists, weights, properties and
// channel views, refreshed after every permutation or resize), and its clusters (one per set carrying it).
#include "call.hpp"

namespace usph::core {

const usph_host_api* make_engine_host_api();

void Simulation::refresh_views() {
  const int32_t n = store_.size();
  for (auto& cp : calls_) {
    Call& c = *cp;
    usph_pass_context& x = c.ctx;
    const double keep_dt = x.dt;
    x = usph_pass_context{};
    x.dt = keep_dt;
    x.struct_size = sizeof(usph_pass_context);
    x.dimensions = uint32_t(settings_.dimensions);
    x.particle_count = n;
    x.kernel = settings_.kernel;
    x.support = support();
    x.spacing = settings_.spacing;
    x.courant = settings_.cfl;
    for (int a = 0; a < 3; ++a) {
      x.period[a] = a < settings_.dimensions ? settings_.period_length[size_t(a)] : 0.0;
      x.period_origin[a] = a < settings_.dimensions ? settings_.period_min[size_t(a)] : 0.0;
      x.position[a] = store_.x(a);
      x.velocity[a] = store_.v(a);
      x.acceleration[a] = store_.a(a);
    }
    x.mass = store_.channel(store_.mass).reals();
    x.density = store_.channel(store_.density).reals();
    x.pressure = store_.channel(store_.pressure).reals();
    x.rest_density = store_.channel(store_.rest_density).reals();
    x.set_index = store_.sets();
    x.global_id = store_.ids();
    x.pinned = store_.pins();
    x.set_is_boundary = set_is_boundary_.data();
    x.set_count = int32_t(sets_.size());
    if (grid_ && !grid_->offsets().empty() && (needs_neighbors_ || !setup_done_)) {
      x.neighbor_offsets = grid_->offsets().data();
      x.neighbors = grid_->neighbors().data();
    }
    x.wide_support = c.wide_support;
    // Only lists built for the store as it is (an emission since makes them stale until the next build).
    if (c.wide_support > 0.0 && c.wide_offsets.size() == size_t(n) + 1) {
      x.wide_neighbor_offsets = c.wide_offsets.data();
      x.wide_neighbors = c.wide_neighbors.data();
    }
    x.set_instances = c.set_instances.empty() ? nullptr : c.set_instances.data();
    x.instance_count = uint32_t(c.instances.size());
    x.cluster_offsets = c.cluster_offsets.data();
    x.cluster_members = c.cluster_members.data();
    x.cluster_set = c.cluster_set.data();
    x.cluster_count = c.cluster_set.empty() ? 0 : int32_t(c.cluster_set.size());
    if (c.weight_channel >= 0)
      x.weight = usph_real_view{store_.channel(c.weight_channel).reals(), 1, 0};
    else
      x.weight = usph_real_view{&c.uniform_weight, 0, 0};
    c.property_views.resize(c.uniform_values.size());
    for (size_t k = 0; k < c.uniform_values.size(); ++k) {
      if (c.property_channels[k] >= 0) {
        Channel& ch = store_.channel(c.property_channels[k]);
        c.property_views[k] = usph_real_view{ch.reals(), 1, ch.elements()};
      } else {
        c.property_views[k] = usph_real_view{c.uniform_values[k].data(), 0, 1};
      }
    }
    x.properties = c.property_views.data();
    c.channel_views.resize(c.channel_ids.size());
    for (size_t k = 0; k < c.channel_ids.size(); ++k) {
      // ABI 1.7: a channel on request that no instance asked for has no storage.
      if (c.channel_ids[k] < 0) {
        c.channel_views[k] = usph_channel_view{nullptr, nullptr, 0, c.desc->channels[k].type, c.desc->channels[k].components};
        continue;
      }
      Channel& ch = store_.channel(c.channel_ids[k]);
      c.channel_views[k] = usph_channel_view{ch.data(), ch.spec().ragged ? ch.offsets().data() : nullptr,
                                             ch.elements(), uint32_t(ch.spec().type), ch.spec().components};
    }
    x.channels = c.channel_views.data();
    x.instance = c.instance;
    x.host = make_engine_host_api();
    x.time = time_;
  }
}

void Simulation::build_clusters() {
  const int32_t n = store_.size();
  const int32_t* set_of = store_.sets();
  for (auto& cp : calls_) {
    Call& c = *cp;
    if (!c.potentially_active || !c.has_cluster) continue;
    // One cluster per set that carries the behavior, members in particle order.
    c.cluster_set.clear();
    std::vector<int32_t> cluster_of_set(sets_.size(), -1);
    for (size_t s = 0; s < sets_.size(); ++s)
      if (c.set_potential[s] && sets_[s].count > 0) {
        cluster_of_set[s] = int32_t(c.cluster_set.size());
        c.cluster_set.push_back(int32_t(s));
      }
    c.cluster_offsets.assign(c.cluster_set.size() + 1, 0);
    for (int32_t i = 0; i < n; ++i)
      if (cluster_of_set[size_t(set_of[i])] >= 0) ++c.cluster_offsets[size_t(cluster_of_set[size_t(set_of[i])]) + 1];
    for (size_t k = 0; k < c.cluster_set.size(); ++k) c.cluster_offsets[k + 1] += c.cluster_offsets[k];
    c.cluster_members.resize(size_t(c.cluster_offsets.back()));
    std::vector<int32_t> fill(c.cluster_offsets.begin(), c.cluster_offsets.end() - 1);
    for (int32_t i = 0; i < n; ++i) {
      const int32_t k = cluster_of_set[size_t(set_of[i])];
      if (k >= 0) c.cluster_members[size_t(fill[size_t(k)]++)] = i;
    }
  }
}

}  // namespace usph::core
