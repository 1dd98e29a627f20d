// The engine: particle sets, behavior calls, the stage scheduler and the integrator.
//
// A Simulation is built (sets, behaviors, instances, particles), then setup() once, then advanced with
// advance_to(). Each step: Morton sort and neighbor lists (only when some active behavior has a pair pass), the
// stages of DESIGN.md run as TBB parallel_for over particle chunks (every active behavior's kernel for the stage
// called back to back per chunk), dt chosen from the scene bounds, CFL, force limit and every behavior's max_dt,
// then symplectic Euler. A step that yields non-finite or exploding state is rolled back and retried at half the
// step; below the scene's dt floor the run stops with a SimulationError naming time, particle, set and behaviors.
//
// Thread-safety: a Simulation is driven from one thread; it parallelises internally.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "usph/abi.h"
#include "usph/core/neighbor_grid.hpp"
#include "usph/core/particle_store.hpp"
#include "usph/core/timeline.hpp"

namespace usph::core {

struct SimulationSettings {
  int dimensions = 3;
  double spacing = 0.01;        // d, m
  double support_factor = 2.0;  // H = support_factor * d
  uint32_t kernel = USPH_KERNEL_CUBIC_SPLINE;
  double max_dt = 1e-2;  // s
  double min_dt = 1e-9;  // s: the floor below which a run stops
  double cfl = 0.25;     // Courant factor for the advective, acoustic and force limits
  double max_speed = 0.0;  // m/s; > 0: a faster particle marks the step as blown up (rolled back, retried)
  // A run that rejects more than this share of its last 64 attempted steps is unstable and stops: the step its
  // limits allow keeps blowing up, and halving it only for the retry lets it grow back (1: never stop for this).
  double max_rejected_share = 0.25;
  // Check every pass's outputs for non-finite values (built-ins and behaviors' real channels) on every attempt,
  // not only on the retry after a non-finite step; the diagnostic then names the pass that wrote one first.
  bool check_passes = false;
  // Debug mode for the gather-only contract (abi.h, pair passes 5): every pass kernel runs on its chunks one after
  // another, and every channel outside the chunk is compared with a copy taken before the call; a kernel that
  // changed a particle outside its range stops the run with a PluginError naming behavior, pass, particle and
  // channel. Slow (a copy of the store per chunk): for testing plugins on small scenes.
  bool check_writes = false;
  std::array<double, 3> period_min{};
  std::array<double, 3> period_length{};  // > 0: periodic axis
};

// The run cannot go on: a blow-up diagnostic (exit code 3 of `usph run`), or a PluginError.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A plugin failed (a status or exception from a kernel, hook or create(), a descriptor the host cannot use):
// exit code 2, like a scene error, since the fix is in the plugin or the scene, not in the step size.
class PluginError : public SimulationError {
 public:
  using SimulationError::SimulationError;
};

// The scene asks for what the simulation cannot give (a track driver that is not a channel, a periodic axis
// shorter than three support radii): exit code 2 as well.
class SetupError : public SimulationError {
 public:
  using SimulationError::SimulationError;
};

struct ParticleSet {
  std::string name;
  bool boundary = false;
  double material_density = 1000.0;  // kg/m^3, for the mass when no behavior gives a rest_density
  struct Use {
    int instance;
    double weight;               // constant weight, used when there is no track
    std::optional<Track> track;  // keyframed weight
  };
  std::vector<Use> uses;
  int32_t count = 0;
  int64_t first_id = -1;  // the global id of its first particle given to add_particles (-1: none yet)
  bool grows = false;  // an emitter adds particles to it: it counts as populated before it has any
  bool populated() const { return count > 0 || grows; }
};

// An emitter (simulation_emit.cpp): new particles of `set` between steps, at the spacing, never closer than
// 0.95 d to any particle, with a given velocity.
struct EmitterSpec {
  int set = -1;                               // receives the particles
  std::vector<std::array<double, 3>> sites;   // nozzle points (a shape sampled at the spacing), or:
  int source_set = -1;                        // the surface of this set's particles: sites at x_j +- d n_j (n_j
                                              // the normal of its neighbors in the set), velocity v_j + velocity
  std::array<double, 3> velocity{};           // m/s of every new particle
  double rate = 0.0;                          // particles/s; 0: a layer at every site each d / |velocity| s
  double start = 0.0;                         // s
  double end = std::numeric_limits<double>::infinity();
};

struct BehaviorInstance {
  std::string name;
  int call = -1;
  std::vector<std::array<double, 3>> values;  // one per property of the behavior
  std::vector<std::optional<Track>> tracks;   // keyframed scalar properties (empty or one per property)
};

// Why the last step took the dt it did.
enum class DtLimit { scene_max, frame, cfl, force, behavior, retry, emitter };
const char* to_string(DtLimit l);

class Simulation {
 public:
  explicit Simulation(SimulationSettings settings);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // ---- building (before setup) ----
  int add_set(const std::string& name, bool boundary, double material_density = 1000.0);
  // One call per distinct behavior descriptor; returns its index (the same for the same descriptor).
  int add_behavior(const usph_behavior_desc* desc, const std::string& source);
  int add_instance(const std::string& name, int call, std::vector<std::array<double, 3>> values);
  // Throws std::invalid_argument for a static boundary set (its weights are 0 for every behavior, abi.h).
  void use(int set, int instance, double weight = 1.0, std::optional<Track> track = std::nullopt);
  // Keyframes scalar property `property` of an instance (time- or channel-driven).
  void set_property_track(int instance, uint32_t property, Track track);
  // Appends particles to a set; global ids follow the order of the calls.
  void add_particles(int set, const std::vector<std::array<double, 3>>& positions,
                     const std::array<double, 3>& velocity = {0.0, 0.0, 0.0});
  // The same with a velocity per particle (as many as positions) and pins (empty, or one flag per particle: a
  // pinned particle (1) keeps its position and zero velocity through every step, yet takes part in every pair sum;
  // a kinematic one (2) follows its set's set_kinematic motion).
  void add_particles(int set, const std::vector<std::array<double, 3>>& positions,
                     const std::vector<std::array<double, 3>>& velocities, const std::vector<uint8_t>& pinned);
  // Whether set a's particles see set b's as neighbors (default: every pair).
  void set_interaction(int a, int b, bool allow);
  // A kinematic motion (simulation_kinematic.cpp): the particles of `set` flagged 2 in add_particles' pins follow
  // x(t) = center + T(t) + R(t) (x0 - center) from their positions x0 at setup, with the velocity of that motion;
  // forces do not move them, yet they take part in every pair sum. motion(t, R, T) fills R (3x3, row-major) and T.
  // Before setup.
  void set_kinematic(int set, std::array<double, 3> center, std::function<void(double, double*, double*)> motion);
  // A deforming kinematic motion (a skinned character): particle k of `set` (the k-th given to add_particles for
  // it) goes where positions(t, out) puts out[k], with that motion's velocity; `set`'s particles must come from one
  // add_particles call. positions may be called from any thread, never concurrently. Before setup.
  void set_kinematic_points(int set, std::function<void(double, std::vector<std::array<double, 3>>&)> positions);
  // Adds an emitter (its set is marked as growing). Before setup.
  void add_emitter(EmitterSpec emitter);
  // The pinned particles of `set` go free at the first step that starts at or after `time` (s).
  void release_pins_at(int set, double time) { pin_releases_.emplace_back(set, time); }
  // Receives plugin reports and warnings (level = USPH_LOG_*). Called from worker threads, serialised.
  void set_log(std::function<void(int, const std::string&)> log) { log_ = std::move(log); }
  // Called after every accepted step (progress display).
  void set_step_observer(std::function<void()> observer) { observer_ = std::move(observer); }

  // Merges every behavior's channel table into the store, plans and evaluates the blend and creates the
  // instances: everything setup() checks before it touches the particles (`usph check` stops here). Throws
  // PluginError on a channel clash or a failed create(). Called by setup() when not called before.
  void prepare();

  // prepare(), then orders particles canonically, runs the setup stage with every set's neighbor lists, and
  // computes the initial state (neighbor lists, then the begin, density and state stages) so that frame 0 shows
  // densities and state channels. Throws PluginError on plugin failure.
  void setup();

  // Steps until time() == t exactly (the last step lands on t). Returns false when the interrupt flag (below)
  // was raised: it then returns after the step in progress, between steps, where save_state() may be called.
  bool advance_to(double t);
  // A flag (set from a signal handler, say) that advance_to reads after every step; nullptr: none.
  void set_interrupt(const std::atomic<bool>* flag) { interrupt_ = flag; }

  // ---- checkpoints (simulation_checkpoint.cpp) ----
  // The whole state between steps, as bytes: every channel (scratch ones too, so a plugin that reads one across
  // steps still resumes exactly), the clock, the step-size controller's state, the pin releases still due and each
  // behavior instance's own bytes (ABI 1.3 save_state). Only after setup() or restore(). Throws PluginError when
  // a behavior's save_state fails.
  std::string save_state() const;
  // Instead of setup(): prepare(), then the state save_state() wrote for the same scene and build. Throws
  // SetupError naming what differs (particle count, a channel's name, type or length, a behavior) and what the
  // bytes lack where they are short or damaged; PluginError when a behavior's load_state refuses its bytes.
  void restore(std::string_view bytes);
  // Behaviors that keep per-instance state (create()) but cannot save it (no save_state: ABI before 1.3):
  // a resumed run restarts them from create(). "id (file), id (file)"; empty when none.
  std::string unsaved_instances() const;

  // ---- inspection ----
  // Particles emitter k has added so far.
  int64_t emitted(size_t k) const;
  double time() const { return time_; }
  int64_t steps() const { return steps_; }
  int64_t rejected_steps() const { return rejected_; }
  double last_dt() const { return last_dt_; }
  DtLimit last_limit() const { return last_limit_; }
  double stepping_seconds() const { return stepping_seconds_; }
  double neighbor_seconds() const { return neighbor_seconds_; }
  // The neighbor stage's parts since setup (s): the grid's key sort, the store's permutation, the lists' build and
  // the wide lists (not carried by checkpoints; for benchmarks).
  struct NeighborParts {
    double sort = 0.0, permute = 0.0, lists = 0.0, wide = 0.0;
  };
  const NeighborParts& neighbor_parts() const { return neighbor_parts_; }
  double stage_seconds(uint32_t stage) const { return stage_seconds_[stage]; }
  const SimulationSettings& settings() const { return settings_; }
  double support() const { return settings_.spacing * settings_.support_factor; }
  ParticleStore& particles() { return store_; }
  const ParticleStore& particles() const { return store_; }
  const std::vector<ParticleSet>& sets() const { return sets_; }
  const NeighborGrid* grid() const { return grid_.get(); }
  // Mean neighbors per particle that has a list, from the last build.
  double mean_neighbors() const;
  // Number of pair passes run per step by active behaviors (for ns-per-interaction figures).
  int pair_passes_per_step() const;
  std::string describe_plan() const;
  // The behaviors' own run statistics (usph_behavior_desc.summary), "id: text; id: text"; empty when none.
  std::string behavior_summaries() const;
  // The behaviors (one per plugin behavior, instances merged), in the order of add_behavior.
  int behavior_count() const { return int(calls_.size()); }
  const char* behavior_id(int call) const;
  // Blended weight of behavior `call` at particle i now (0 where the set does not carry it).
  double weight_of(int call, int32_t particle) const;
  // Names of the behavior instances used by set s with a non-zero weight.
  std::string active_behaviors(int set) const;
  // When each behavior instance of a set is active (weight > 0), for the plan.
  std::string describe_timeline() const;

 private:
  struct Call;
  struct HostContext;
  friend struct HostApi;

  void allocate_channels();
  void allocate_requested_channels();
  ChannelId add_plugin_channel(const Call& c, const usph_channel_desc& cd);
  // What instance_info points into: the uniform values' addresses and whether each property varies.
  struct InstanceInfoStorage {
    std::vector<const usph_real*> properties;
    std::vector<uint8_t> varies;
  };
  usph_instance_info instance_info(const Call& c, InstanceInfoStorage& store, const std::string& name) const;
  void plan_neighbors();
  void plan_wide_lists();
  void create_instances();
  void plan_blend();
  // first: the storage decisions too; grown_from >= 0: particles from there on are new (an emission), so every
  // per-particle blend is refreshed and they get their mass.
  void evaluate_blend(bool first, int32_t grown_from = -1);
  double use_weight(const ParticleSet::Use& u, int32_t particle) const;
  double instance_value(const BehaviorInstance& inst, uint32_t k, int comp, int32_t particle) const;
  void blend_per_particle(Call& c);
  void refresh_views();
  void build_clusters();
  void compute_initial_state();
  void sort_and_build(bool setup);
  void run_stage(uint32_t stage);
  void run_pass_all(Call& call, uint32_t pass);
  void fail_plugin(const Call& call, int pass, const char* name, uint32_t stage, usph_status status);
  void step(double limit);
  double choose_dt(double cap, DtLimit& why, int32_t& culprit);
  bool integrate_and_check(double dt, int32_t& bad, std::string& what, bool& non_finite);
  [[noreturn]] void stop(const std::string& reason, int32_t particle);

  SimulationSettings settings_;
  // Lent in turn to the grid's sort, the store's permutation and the rollback copy (scratch_arena.hpp).
  ScratchArena scratch_;
  ParticleStore store_;
  std::vector<ParticleSet> sets_;
  std::vector<BehaviorInstance> instances_;
  std::vector<std::unique_ptr<Call>> calls_;
  std::vector<std::pair<int, int>> mask_overrides_off_;
  std::unique_ptr<NeighborGrid> grid_;
  InteractionMask mask_, setup_mask_;
  std::vector<uint8_t> set_is_boundary_;
  std::vector<int32_t> permutation_;
  // Where each chunk of the store starts in the rollback copy (integrate_and_check), chunks + 1 entries.
  std::vector<int64_t> rollback_start_;
  bool needs_neighbors_ = false;
  bool timeline_dynamic_ = false;       // some weight or property is keyframed: re-evaluate every step
  bool mass_follows_rest_density_ = false;
  bool prepared_ = false;
  bool setup_done_ = false;
  double time_ = 0.0;
  int64_t steps_ = 0;
  int64_t rejected_ = 0;
  uint64_t attempts_ = 0;         // the last 64 attempted steps, newest in bit 0: 1 = rejected
  int32_t attempts_seen_ = 0;     // how many of them there are yet (at most 64)
  void note_attempt(bool rejected, const std::string& what, int32_t particle);
  double last_dt_ = 0.0;
  std::vector<std::pair<int, double>> pin_releases_;  // (set, time), released ones removed
  void release_due_pins();
  struct Kinematic {
    int set;
    std::array<double, 3> center;
    std::function<void(double, double*, double*)> motion;                 // rigid, or:
    std::function<void(double, std::vector<std::array<double, 3>>&)> points;  // per particle
  };
  std::vector<Kinematic> kinematics_;
  ChannelId kinematic_origin_ = -1;
  void apply_kinematics(double t);
  void apply_point_motion(const Kinematic& k, double t);
  struct Emitter;
  std::vector<Emitter> emitters_;
  double emitted_until_ = 0.0;  // time up to which emission is accounted for
  void emit_due();
  void append_emitted(int set, const std::vector<std::array<double, 3>>& x, const std::vector<std::array<double, 3>>& v);
  DtLimit last_limit_ = DtLimit::scene_max;
  double stepping_seconds_ = 0.0;
  double neighbor_seconds_ = 0.0;
  NeighborParts neighbor_parts_;
  double stage_seconds_[USPH_STAGE_COUNT] = {};
  int64_t next_global_id_ = 0;
  std::function<void(int, const std::string&)> log_;
  std::function<void()> observer_;
  const std::atomic<bool>* interrupt_ = nullptr;
  // First plugin failure inside a parallel stage (under a mutex).
  struct Failure;
  std::unique_ptr<Failure> failure_;
  struct Producer;
  std::unique_ptr<Producer> producer_;
  bool checking_ = false;  // this attempt checks pass outputs
  std::vector<ChannelId> checked_channels_;
  std::string failure_text() const;
  void flush_reports(const char* where);
  void begin_checked_attempt();
  void check_outputs(const Call* call, int pass, uint32_t stage, int32_t begin, int32_t end);
  // check_writes: one kernel call on [begin, end) between a copy of every channel and the comparison with it.
  usph_status call_checked(const Call& call, uint32_t pass, const usph_pass_context& x);
  std::vector<std::string> write_shadow_;
};

}  // namespace usph::core
