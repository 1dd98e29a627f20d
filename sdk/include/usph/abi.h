/*
 * usph behavior ABI, version 1.
 *
 * The stable C contract between the usph host and behavior plugins. Only fixed-width C types cross this
 * boundary: no STL, no exceptions, no C++ classes, so a plugin built with another compiler or standard library
 * still loads. Every descriptor starts with struct_size (and the top-level ones with the ABI version) so that
 * either side can grow by appending fields in a new minor version:
 *   - the host refuses another major, a newer minor, or a struct larger than the host knows;
 *   - the host zero-fills the fields an older plugin's (smaller) struct lacks.
 * A published struct or function signature never changes: fields are appended (minor) or a numbered successor
 * is added (major).
 *
 * Thread-safety: descriptors are immutable after the entry returns. Pass kernels are called concurrently on
 * disjoint particle ranges and must write only to the particles of their range (gather, never scatter). Stage
 * hooks, max_dt, create and destroy are called from one thread at a time.
 *
 * Versions: 1.0 the first release; 1.1 appends usph_property_desc.unit_2d and usph_behavior_desc.summary, names
 * usph_pass_desc's reserved field flags (USPH_PASS_ON_DEMAND) and adds the status USPH_UNSTABLE; 1.2 appends
 * usph_pass_context.pinned and period_origin; 1.3 appends usph_behavior_desc.save_state and load_state (instance
 * state for checkpoints); 1.4 appends usph_behavior_desc.particles_added (a store that grows: emitters) and
 * wide_support_factor with usph_pass_context.wide_support, wide_neighbor_offsets and wide_neighbors (a second, longer
 * neighbor list between a behavior's sets and the others: control particles); 1.5 appends
 * usph_behavior_desc.boundary_lists (boundary particles listed against the behavior's sets: a wall that takes its
 * pressure from the fluid beside it); 1.6 appends usph_pass_context.set_instances and instance_count (which of the
 * behavior's instances each set lists, so one merged call can keep apart bodies of different instances); 1.7 adds
 * the channel flag USPH_CHANNEL_ON_REQUEST and appends usph_behavior_desc.channel_requests (a channel allocated only
 * when an instance asks for it) and usph_instance_info.property_varies. A 1.0 plugin loads unchanged (the host zero-fills what it lacks).
 *
 * Units. SI throughout. A 2D scene is a slice of unit depth: a particle's mass is rest_density * d^2, in kg per
 * metre of depth; density stays kg/m^3 and pressure Pa; a force per particle is N per metre of depth (so an
 * acceleration is m/s^2 as in 3D). A property whose unit reads differently in 2D says so in unit_2d.
 *
 * Pair passes: the contract (ABI 1).
 *  1. Range. A kernel's [begin, end) indexes the whole particle store: particles of every set, boundary
 *     particles, and particles whose weight for this behavior is 0. The host does not filter, because a behavior
 *     often prepares data its neighbors read (the fluid packs the volumes of boundary particles, which carry no
 *     fluid). A kernel skips what it must not change: a particle of weight 0 gets no force from the behavior
 *     (usph::sdk::for_each_weighted). Only a behavior whose weight is 0 everywhere is skipped as a whole.
 *  2. Lists. neighbors[neighbor_offsets[i] .. neighbor_offsets[i+1]) are the particles j != i with
 *     |x_i - x_j| < support (strict; minimum image on periodic axes; 0 for coincident particles), of every set
 *     that i's set interacts with (the scene's interacts_with), whatever their behaviors or weights. The order is
 *     deterministic (the same for any thread count). The grid measures distances on shifted copies, so a term
 *     that needs r < H exactly tests it again.
 *  3. Who has a list. Outside setup, particles of non-boundary sets that carry a behavior with a pair pass outside
 *     setup, and (1.5) particles of boundary sets when an active behavior asks for boundary_lists: theirs hold only
 *     the particles of the non-boundary sets that can carry that behavior. Every other particle has an empty list,
 *     and neighbor_offsets is NULL when no behavior has such a pass. In the setup stage (its passes and its hook) every particle has its list.
 *  4. Lifetime. Lists and particle indices are fixed from the begin stage to the end stage of a step; the host
 *     sorts particles between steps. Never keep a raw index across steps: keep a particle-index channel, which
 *     the host remaps on every permutation.
 *  5. Gather only. A kernel writes only the particles of its range, and reads other particles' values only when
 *     an earlier stage wrote them (within a stage every behavior's kernels run chunk after chunk).
 *  6. Pair weights. A pair term of a behavior between i and j is scaled by w_ij = min(w_i, w_j)
 *     (usph::sdk::pair_weight): symmetric, so a pair force gathered on both sides conserves momentum; equal to w
 *     where the weight is uniform, so blending is linear; 0 when either side carries none of the behavior. The
 *     rest of i's weight, w_i - w_ij >= 0, faces a neighbor that is not (fully) of this behavior; the fluid
 *     treats it as a boundary (a static boundary particle has w = 0). State sums such as the density are
 *     kinematic and take every neighbor unweighted.
 *  7. Repetition. Stages begin to solve may run more than once for one step: a rejected step is rolled back and
 *     retried from begin, and the state of frame 0 is computed once before the first step. Kernels and hooks
 *     must give the same result for the same inputs (a capture on a weight transition checks its own state).
 */
#ifndef USPH_ABI_H
#define USPH_ABI_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define USPH_ABI_MAJOR 1
#define USPH_ABI_MINOR 7

/* The section that holds a plugin's exported aliases (at most 8 bytes), so the host can list them without
 * loading the file, the entry alias name, and the prefix of the alias that advertises each behavior id. */
#define USPH_PLUGIN_SECTION_NAME "usph_v1"
#define USPH_ENTRY_SYMBOL "usph_plugin_entry"
#define USPH_BEHAVIOR_SYMBOL_PREFIX "usph_behavior_"

/* The real number type of every hot array. Its size is recorded in the library descriptor so that a plugin
 * built for another precision is refused by name. */
typedef double usph_real;

/* ---------------------------------------------------------------------------------------------------------
 * Status codes. Every callback returns one; a message goes through usph_host_api.report first.
 * ------------------------------------------------------------------------------------------------------- */
typedef int32_t usph_status;
#define USPH_OK 0
#define USPH_ERROR 1            /* generic failure; the message was reported */
#define USPH_INVALID_ARGUMENT 2 /* a property or channel value is outside what the behavior handles */
#define USPH_OUT_OF_MEMORY 3
#define USPH_NON_FINITE 4       /* the behavior detected NaN or infinity in its own results */
#define USPH_EXCEPTION 5        /* a C++ exception was caught at the boundary (sdk.hpp's firewall) */
#define USPH_UNSUPPORTED 6      /* e.g. a 2D-only behavior in a 3D scene */
#define USPH_UNSTABLE 7         /* 1.1: the behavior's own stability check failed (a solver's error far above its
                                   tolerance): the host rolls the step back and retries it at half the step */

/* report() levels */
#define USPH_LOG_INFO 0
#define USPH_LOG_WARNING 1
#define USPH_LOG_ERROR 2

/* ---------------------------------------------------------------------------------------------------------
 * Properties: typed, documented, ranged scene parameters (OpenFX-style). The host owns the values: it parses the
 * scene, checks ranges, evaluates keyframes, blends instances and hands each pass a view.
 * ------------------------------------------------------------------------------------------------------- */
#define USPH_PROP_REAL 1
#define USPH_PROP_INT 2  /* stored as a real holding an integer value */
#define USPH_PROP_BOOL 3 /* stored as 0.0 or 1.0 */
#define USPH_PROP_ENUM 4 /* stored as the 0-based index into enum_values */
#define USPH_PROP_VEC3 5 /* three reals; a 2D scene gives two and the third is 0 */

#define USPH_PROP_ANIMATABLE 0x1u   /* may carry a keyframe track */
#define USPH_PROP_PER_PARTICLE 0x2u /* may vary per particle (blending, channel-driven tracks) */
#define USPH_PROP_DERIVED 0x4u      /* absent from the scene means "derive it": the view holds NaN */

typedef struct usph_property_desc {
  uint32_t struct_size; /* sizeof(usph_property_desc) as the plugin saw it */
  uint32_t type;        /* USPH_PROP_* */
  const char* name;     /* snake_case scene key */
  const char* doc;      /* one sentence: what it is and what it does */
  const char* unit;     /* SI unit ("m/s", "kg/m^3", "1" for dimensionless) */
  usph_real default_value[3];
  usph_real min_value; /* inclusive hard bounds, applied to every component */
  usph_real max_value;
  uint32_t flags;          /* USPH_PROP_ANIMATABLE | ... */
  uint32_t reserved;       /* zero */
  const char* enum_values; /* USPH_PROP_ENUM only: "name_a|name_b|name_c" */
  /* 1.1: the unit as it reads in a 2D scene (a slice of unit depth), when it differs from `unit`
   * ("kg/m^2 per metre of depth"); NULL: the same as in 3D. */
  const char* unit_2d;
} usph_property_desc;

/* A property (or weight) as a pass sees it: value of particle i, component c is
 * data[i * stride + c * component_stride]. stride 0 means one value for every particle (uniform). */
typedef struct usph_real_view {
  const usph_real* data;
  int64_t stride;
  int64_t component_stride;
} usph_real_view;

/* ---------------------------------------------------------------------------------------------------------
 * Channels: per-particle arrays a behavior needs besides the built-ins. The host owns all storage (structure of
 * arrays) and applies every sort permutation to every channel; a plugin never re-sorts anything.
 * ------------------------------------------------------------------------------------------------------- */
#define USPH_CHANNEL_REAL 1
#define USPH_CHANNEL_INT32 2
#define USPH_CHANNEL_PARTICLE_INDEX 3 /* int32 indices into the particle arrays; remapped on every permutation */

#define USPH_CHANNEL_PERSISTENT 0x1u /* kept across steps (default: scratch, contents undefined at step start) */
#define USPH_CHANNEL_RAGGED 0x2u     /* variable number of elements per particle (CSR) */
#define USPH_CHANNEL_NO_OUTPUT 0x4u  /* not written to output frames */
/* 1.7: allocated only when an instance asks for it through usph_behavior_desc.channel_requests (a solver's warm
 * start that only one of the behavior's methods reads), so a scene pays for it only when it uses it. Unrequested,
 * its view has data NULL (offsets NULL, component_stride 0) and the behavior must not touch it; a channel of the
 * same name that another behavior declares without this flag or requests is allocated, and then both see it. Such
 * a channel cannot drive a keyframe track (the requests come after the tracks are resolved). */
#define USPH_CHANNEL_ON_REQUEST 0x8u

typedef struct usph_channel_desc {
  uint32_t struct_size;
  uint32_t type;       /* USPH_CHANNEL_* */
  uint32_t components; /* 1..9 */
  uint32_t flags;      /* USPH_CHANNEL_PERSISTENT | ... */
  const char* name;    /* shared by name: two behaviors naming the same channel (same type) share it */
  const char* doc;
  const char* unit;
  usph_real default_value; /* initial value of every element (rounded for integer channels) */
} usph_channel_desc;

/* A channel as a pass sees it. Storage is component-major: element e (a particle index for flat channels, a
 * position in the ragged data for ragged ones), component c is at data[c * component_stride + e].
 * Ragged: particle i owns elements [offsets[i], offsets[i+1]). */
typedef struct usph_channel_view {
  void* data;
  const int32_t* offsets; /* ragged only, else NULL */
  int64_t component_stride;
  uint32_t type;
  uint32_t components;
} usph_channel_view;

/* ---------------------------------------------------------------------------------------------------------
 * Stages and passes.
 * ------------------------------------------------------------------------------------------------------- */
#define USPH_STAGE_SETUP 0     /* once, before the first step, with every set's neighbor lists (boundaries too) */
#define USPH_STAGE_NEIGHBORS 1 /* host: Morton sort and CSR neighbor lists; no behavior passes */
#define USPH_STAGE_BEGIN 2     /* weights and properties evaluated; transitions (capture/drop state) */
#define USPH_STAGE_DENSITY 3   /* per-pair state sums: density, color field, displacement gradient */
#define USPH_STAGE_STATE 4     /* per-particle: pressure from the equation of state, stress from strain */
#define USPH_STAGE_FORCES 5    /* per-particle and per-pair accelerations (acceleration is zeroed before) */
#define USPH_STAGE_CLUSTERS 6  /* per-cluster: total force and torque, rigid projection */
#define USPH_STAGE_SOLVE 7     /* iterative solvers on predicted state */
#define USPH_STAGE_INTEGRATE 8 /* after the host's symplectic Euler update: constraints (pins, rigid) */
#define USPH_STAGE_END 9       /* heat update, diagnostics */
#define USPH_STAGE_COUNT 10

#define USPH_PASS_PARTICLE 1 /* kernel gets a range of particles */
#define USPH_PASS_PAIR 2     /* kernel gets a range of particles and gathers over their CSR neighbor lists */
#define USPH_PASS_CLUSTER 3  /* kernel gets a range of clusters (cluster_offsets/cluster_members) */

#define USPH_KERNEL_CUBIC_SPLINE 1
#define USPH_KERNEL_WENDLAND_C2 2

struct usph_host_api;

/* Everything a kernel may read or write. The built-in pointers are valid for particle_count particles; the
 * kernel owns [begin, end) of them (or of the clusters) for writing. Arrays are component-major per axis. */
typedef struct usph_pass_context {
  uint32_t struct_size;
  uint32_t dimensions; /* 2 or 3; the z arrays exist (all zero) in 2D */
  int32_t begin;       /* first particle (or cluster) of the range */
  int32_t end;         /* one past the last */
  int32_t particle_count;
  uint32_t kernel;      /* USPH_KERNEL_* */
  usph_real time;       /* simulated time at the start of the step, s */
  usph_real dt;         /* s: the step being taken in integrate and end; in earlier stages the previous step's
                           (dt is chosen after the forces), 0 in setup and the first step */
  usph_real support;    /* kernel support radius H, m: neighbors are closer than H */
  usph_real spacing;    /* particle spacing d, m */
  usph_real period[3];  /* > 0: that axis is periodic with this length (use minimum image); 0: not */
  usph_real courant;    /* the scene's CFL factor: scale acoustic and viscous step limits by it */

  /* built-in channels */
  usph_real* position[3];     /* m */
  usph_real* velocity[3];     /* m/s */
  usph_real* acceleration[3]; /* m/s^2, summed over behaviors in the forces stage */
  usph_real* mass;            /* kg; in 2D kg per metre of depth (rest_density * d^2) */
  usph_real* density;         /* kg/m^3 */
  usph_real* pressure;        /* Pa */
  const usph_real* rest_density; /* kg/m^3 as blended from behaviors' rest_density property; NaN where none */
  const int32_t* set_index;   /* index of the particle's set */
  const int64_t* global_id;   /* stable over sorting */
  const uint8_t* set_is_boundary; /* per set: 1 for static boundary sets */
  int32_t set_count;
  int32_t reserved0;

  /* CSR neighbor lists, self excluded: neighbors of i are neighbors[neighbor_offsets[i] .. [i+1]); see "Pair
   * passes" at the top for who has a list and what it holds */
  const int32_t* neighbor_offsets;
  const int32_t* neighbors;

  /* clusters (the particles of each set that carry this behavior): members of cluster k are
   * cluster_members[cluster_offsets[k] .. cluster_offsets[k+1]); cluster_set[k] is its set index */
  const int32_t* cluster_offsets;
  const int32_t* cluster_members;
  const int32_t* cluster_set;
  int32_t cluster_count;
  int32_t reserved1;

  /* this behavior: weight in [0,1] per particle, properties and channels in the descriptor's table order */
  usph_real_view weight; /* 0 for particles that do not carry the behavior (boundaries always) */
  const usph_real_view* properties;
  const usph_channel_view* channels;
  void* instance; /* what create() returned */

  const struct usph_host_api* host;
  void* host_context; /* opaque; pass it back to host functions */

  /* 1.2: nonzero where the host moves the particle itself, else 0: 1 held in place (a `pinned` set: zero velocity
   * after integrate), 2 (1.4) kinematic (a prescribed motion, with its velocity); forces move neither. Never NULL
   * from a 1.2 host. Read it through usph::sdk::pinned, which checks struct_size. */
  const int32_t* pinned;
  usph_real period_origin[3]; /* 1.2: where each periodic axis starts: the host wraps x into
                                 [period_origin, period_origin + period) */

  /* 1.4: the wide list of a behavior with wide_support_factor > 0 (see there), in its pair passes and hooks from
   * the begin stage to the end stage; NULL otherwise. wide_neighbors[wide_neighbor_offsets[i] .. [i+1]) are the
   * particles j closer than wide_support (strict; minimum image) such that exactly one of i, j is of a set that can
   * carry this behavior, neither of a boundary set, whatever interacts_with says; deterministic order. */
  usph_real wide_support;
  const int32_t* wide_neighbor_offsets;
  const int32_t* wide_neighbors;

  /* 1.6: per set (set_count entries), bit k set when the set lists the k-th instance of this behavior (in the
   * scene's order) with a weight that can be positive; instance_count instances, at most 64 (the scene refuses
   * more). The instances of one behavior run as one merged call with the summed weight; this tells them apart where
   * it matters: elastic bonds form only between particles whose sets share an instance, so two touching bodies of
   * different materials stay two bodies. Read it through usph::sdk::share_instance, which checks struct_size. */
  const uint64_t* set_instances;
  uint32_t instance_count;
  uint32_t reserved2;
} usph_pass_context;

typedef usph_status (*usph_kernel_fn)(const usph_pass_context* ctx);

#define USPH_PASS_ON_DEMAND 0x1u /* 1.1: run only through usph_host_api.run_pass, never by its stage */

typedef struct usph_pass_desc {
  uint32_t struct_size;
  uint32_t kind;  /* USPH_PASS_* */
  uint32_t stage; /* USPH_STAGE_*, not SETUP's neighbors; for an on-demand pass, the stage whose hook runs it */
  uint32_t flags; /* 1.1: USPH_PASS_ON_DEMAND (1.0 plugins leave this reserved field 0) */
  const char* name; /* shown in the plan and in error messages */
  usph_kernel_fn kernel;
} usph_pass_desc;

/* Within one stage the host calls every active behavior's kernels back to back on each chunk, so a kernel may
 * read other particles' values only when they were written in an earlier stage. A behavior needing several
 * dependent sweeps inside a stage runs them from its stage hook with usph_host_api.run_pass. */

/* ---------------------------------------------------------------------------------------------------------
 * Host function table, handed to the entry. Functions taking host_context may be called only from the callback
 * that received that context, and (marked serial) only from hooks, never from pass kernels.
 * ------------------------------------------------------------------------------------------------------- */
typedef struct usph_host_api {
  uint32_t struct_size;
  uint16_t abi_major;
  uint16_t abi_minor;
  /* Tags the message with plugin, behavior and pass. host_context may be NULL (from init). Thread-safe. */
  void (*report)(void* host_context, int32_t level, const char* message);
  /* serial: give ragged channel `channel` (index in the behavior's table) counts[i] elements for particle i;
   * contents become the channel default. */
  usph_status (*ragged_resize)(void* host_context, uint32_t channel, const int32_t* counts);
  /* serial: run pass `pass` (index in the behavior's pass table) over every particle, in parallel. */
  usph_status (*run_pass)(void* host_context, uint32_t pass);
  /* serial: parallel reduction over particles [0, particle_count) of values[i] where the weight is > 0.
   * op: 0 sum, 1 max, 2 min. */
  usph_status (*reduce)(void* host_context, const usph_real* values, int32_t op, usph_real* out);
} usph_host_api;

#define USPH_REDUCE_SUM 0
#define USPH_REDUCE_MAX 1
#define USPH_REDUCE_MIN 2

/* ---------------------------------------------------------------------------------------------------------
 * Behaviors and libraries.
 * ------------------------------------------------------------------------------------------------------- */

/* What create() learns about the instance it makes; properties hold the instance's uniform values. */
typedef struct usph_instance_info {
  uint32_t struct_size;
  uint32_t dimensions;
  usph_real spacing;
  usph_real support;
  const usph_real* const* properties; /* per property, pointer to its 1 or 3 values */
  const char* instance_name;
  /* 1.7: per property, 1 where passes will see it vary (keyframed, following a channel, or differing between the
   * sets and merged instances: a view with stride 1), so properties holds only its value at the start; 0 where
   * that value holds for every particle and step. Read it through usph::sdk::varies, which checks struct_size. */
  const uint8_t* property_varies;
} usph_instance_info;

typedef struct usph_behavior_desc {
  uint32_t struct_size;
  uint16_t abi_major;
  uint16_t abi_minor;
  const char* id;      /* C identifier, unique across loaded plugins: "gravity", "fluid" */
  const char* version; /* the behavior's own version, "1.2.0" */
  const char* doc;     /* one paragraph, naming the paper and equations it implements */

  const usph_property_desc* properties;
  uint32_t property_count;
  uint32_t channel_count;
  const usph_channel_desc* channels;
  const usph_pass_desc* passes;
  uint32_t pass_count;

  /* Bit s set: stage_hook is called once, serially, at the start of stage s each step (setup once). */
  uint32_t hook_stages;
  usph_status (*stage_hook)(const usph_pass_context* ctx, uint32_t stage);

  /* Optional: largest stable step now, in seconds (called serially after the forces; ctx covers all). */
  usph_status (*max_dt)(const usph_pass_context* ctx, usph_real* out_dt);

  /* Optional per-instance state (MuJoCo-style: the descriptor is stateless, the instance holds state). */
  usph_status (*create)(const usph_instance_info* info, void** out_instance);
  void (*destroy)(void* instance);

  /* 1.1, optional: run statistics for the run's summary line (a solver's iteration counts), one line of plain
   * text written into buf (NUL-terminated, at most size bytes). Called once, serially, at the end of a run. */
  usph_status (*summary)(void* instance, char* buf, uint32_t size);

  /* 1.3, optional (both or neither): the instance's state as bytes, for checkpoints (`output.checkpoint`,
   * `usph run --resume`). Everything the behavior keeps outside channels that a later step reads: what create()
   * and the setup stage computed (a resumed run runs neither setup nor its hooks) and what steps changed (a rigid
   * body's motion, a solver's counters). Channels are saved by the host. Both are called serially between steps.
   * save_state: with buf NULL and capacity 0 it writes the size it needs into *size; then with a buffer of that
   * capacity it writes the bytes and their count into *size. load_state: once, after create() on a resumed run,
   * with exactly what save_state wrote (from another process of the same plugin build); it checks every length
   * and returns USPH_INVALID_ARGUMENT on bytes it cannot use. A behavior with create() but no save_state
   * restarts from create() on resume, and the host warns (usph::sdk::save_state / load_state, state.hpp). */
  usph_status (*save_state)(void* instance, void* buf, uint64_t capacity, uint64_t* size);
  usph_status (*load_state)(void* instance, const void* buf, uint64_t size);

  /* 1.4, optional: the host appended particles [ctx->begin, ctx->end) to the store between steps (an emitter), at
   * the end of the arrays, before the next step sorts them in. Their position, velocity, mass, set and this
   * behavior's weight and properties are set; every channel holds its default (ragged ones no elements). Set up
   * what the setup stage would have given them (a volume, an initial temperature). Called serially, once per
   * emission, for every behavior active somewhere; no neighbor lists (neighbor_offsets is NULL), cluster arrays
   * as of the last step; write only the new particles. A behavior without it sees the new particles with channel
   * defaults. Particle counts change only here, between steps. */
  usph_status (*particles_added)(const usph_pass_context* ctx);

  /* 1.4, optional: > 1 asks for a second neighbor list of radius wide_support_factor x support (at most 4), built
   * every step the behavior is active from the same grid: it pairs the particles of the sets that can carry the
   * behavior with those of every other non-boundary set, both ways, and nothing else (control particles and the
   * fluid they steer; usph_pass_context.wide_*). The main lists stay at the support. 0: none. */
  usph_real wide_support_factor;

  /* 1.5, optional: nonzero asks that particles of boundary sets have neighbor lists in every step the behavior is
   * active, holding their neighbors in the non-boundary sets that can carry the behavior (never other boundary
   * particles), so a pass can compute a value on the wall from the fluid beside it (the fluid's wall pressure,
   * Adami et al. 2012). The lists of the behavior's own particles are unchanged. 0: boundaries have none. */
  uint32_t boundary_lists;

  /* 1.7, required when a channel carries USPH_CHANNEL_ON_REQUEST, else optional: bit k set asks the host to
   * allocate the k-th channel of the table (k < 64; bits of channels without the flag are ignored). Called once,
   * serially, before create(), with the info create() gets, for every instance that can be active; a scene's merged
   * instances of one behavior are one call. A pure function of the info: it must not keep state. */
  uint64_t (*channel_requests)(const usph_instance_info* info);
} usph_behavior_desc;

typedef struct usph_library_desc {
  uint32_t struct_size;
  uint16_t abi_major;
  uint16_t abi_minor;
  uint32_t real_size; /* sizeof(usph_real) the plugin was built with */
  uint32_t behavior_count;
  const char* name;    /* library name for messages */
  const char* version; /* library version */
  const usph_behavior_desc* const* behaviors;
  /* Optional, called once after the descriptors validate. On failure write a reason into message. */
  usph_status (*init)(const usph_host_api* host, char* message, uint32_t message_size);
} usph_library_desc;

/* The one entry symbol (exported as USPH_ENTRY_SYMBOL through a sectioned alias). The host passes its own ABI
 * version and function table; the plugin returns its static library descriptor (or NULL on failure). */
typedef const usph_library_desc* (*usph_entry_fn)(uint32_t host_abi_major, uint32_t host_abi_minor,
                                                  const usph_host_api* host);

#ifdef __cplusplus
}
#endif

#endif /* USPH_ABI_H */
