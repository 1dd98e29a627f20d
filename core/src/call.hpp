// Internal: one behavior descriptor as the scheduler runs it (all instances of that plugin behavior merged).
#pragma once

#include <atomic>
#include <mutex>
#include <string>
#include <vector>

#include "usph/core/simulation.hpp"

namespace usph::core {

// "setup", "neighbors", ... for messages and the plan ("?" past the last stage).
const char* stage_label(uint32_t stage);

struct Simulation::HostContext {
  Simulation* sim = nullptr;
  int call = -1;
  int pass = -1;  // -1: a hook or max_dt
  // Reports are collapsed per stage, since every chunk of a pass tends to say the same thing: an error is kept
  // (with its count) for the failure message; a repeated warning or info line is printed once, then counted.
  std::string last_error;
  int64_t error_count = 0;
  std::string last_report;
  int32_t last_level = 0;
  int64_t repeats = 0;
};

struct Simulation::Call {
  const usph_behavior_desc* desc = nullptr;
  std::string source;  // file it came from, for messages
  std::vector<int> instances;
  void* instance = nullptr;
  bool created = false;

  bool active = false;              // weight > 0 somewhere at the current time
  bool potentially_active = false;  // weight > 0 somewhere at some time
  bool dynamic = false;             // a weight or property of its instances is keyframed
  bool per_particle = false;        // a track is driven by a channel: blend per particle
  std::vector<uint8_t> set_potential;  // per set: could carry weight
  // Per set: bit k for instances[k] when the set's use of it could carry weight (ABI 1.6 set_instances).
  std::vector<uint64_t> set_instances;
  std::vector<uint8_t> property_dynamic;  // per property: keyframed or differing between instances/sets
  bool has_pair = false;     // a pair pass after setup: the host builds neighbor lists every step
  bool setup_lists = false;  // a pair pass or a hook in setup, which sees every particle's list
  bool has_cluster = false;
  int rest_density_property = -1;
  std::vector<double> set_weight;                          // per set, summed over instances, clamped to 1
  std::vector<std::vector<std::array<double, 3>>> set_values;  // per set, per property

  ChannelId weight_channel = -1;
  double uniform_weight = 0.0;
  std::vector<std::array<double, 3>> uniform_values;  // per property
  std::vector<ChannelId> property_channels;           // -1 where uniform
  std::vector<usph_real_view> property_views;
  std::vector<ChannelId> channel_ids;
  std::vector<usph_channel_view> channel_views;
  std::vector<int32_t> cluster_offsets, cluster_members, cluster_set;
  // ABI 1.4 wide list (wide_support_factor > 0): the behavior's sets against every other non-boundary set.
  double wide_support = 0.0;
  InteractionMask wide_mask;
  std::vector<int32_t> wide_offsets, wide_neighbors;
  std::vector<HostContext> contexts;  // one per pass, then one for hooks and max_dt
  usph_pass_context ctx{};            // refreshed after every permutation
};

// The first plugin failure of an attempt (under the mutex), and how many kernel calls of that pass failed.
struct Simulation::Failure {
  std::mutex mutex;
  bool failed = false;
  bool non_finite = false;  // USPH_NON_FINITE: retried, with pass checks
  bool retryable = false;   // USPH_NON_FINITE or USPH_UNSTABLE: the step is rolled back and retried
  int call = -1;
  int pass = -1;  // -1: a hook or max_dt
  std::string pass_name;
  uint32_t stage = 0;
  usph_status status = USPH_OK;
  double time = 0.0;
  int64_t failed_calls = 0;
  int64_t total_calls = 1;  // chunks the stage ran the pass on
  void clear() {
    failed = non_finite = retryable = false;
    call = pass = -1;
    failed_calls = 0;
    total_calls = 1;
  }
};

// The first non-finite value a checked attempt found (check_passes), and who wrote it.
struct Simulation::Producer {
  std::atomic<bool> found{false};
  uint32_t stage = 0;
  std::string who;      // "behavior 'x' (file) pass 'p'", or the host's integration
  std::string channel;  // channel name (component appended)
  int32_t particle = -1;
  int64_t count = 0;    // non-finite values in the range where it was found
};

}  // namespace usph::core

namespace usph::core {

// An emitter and what it has done so far (saved in checkpoints).
struct Simulation::Emitter {
  EmitterSpec spec;
  double pending = 0.0;    // rate mode: particles due and not yet placed (capped at one per site)
  double travelled = 0.0;  // layer mode: distance the last layer has moved since it was placed
  uint64_t cursor = 0;     // next site to try (round robin)
  int64_t emitted = 0;
};

}  // namespace usph::core
