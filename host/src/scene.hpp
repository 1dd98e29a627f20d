// Scene files (YAML): parsing, validation with file:line:column errors, and building a Simulation.
//
// parse_scene() checks the structure and every scene-level key; resolve_scene() loads the plugins the scene
// references and checks each behavior's properties against the plugin's property table; build_simulation()
// samples the sets and wires behaviors, instances and sets into a core::Simulation.
#pragma once

#include <array>
#include <limits>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "expression.hpp"
#include "plugin_loader.hpp"
#include "usph/core/simulation.hpp"

namespace usph::host {

// A scene error: what() is "file:line:column: error: ...".
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Parser;
class SkinnedMesh;

struct SourcePos {
  int line = 0, column = 0;  // 1-based; 0 when unknown
};

struct ShapeSpec {
  enum class Kind { box, sphere, sheet, tube, gltf } kind = Kind::box;
  std::array<double, 3> min{}, max{}, center{};  // a sheet's or a glTF mesh's min and max: its bounding box
  std::array<double, 3> origin{}, u{}, v{};      // a sheet's corner and unit directions (v orthogonal to u; 0 in 2D);
                                                 // a tube's base centre and axis (u)
  std::array<double, 2> size{};                  // a sheet's extent along u and v, m
  double radius = 0.0;
  bool hollow = false;
  int layers = 2;
  bool open_top = false;
  // `gltf: {file, animation, scale, origin, time}`: the inside of a skinned mesh posed at `time` (s) of the
  // animation, scaled by `scale` (m per model unit) and moved to `origin` (skin_shape.cpp).
  std::shared_ptr<const SkinnedMesh> skin;
  double skin_scale = 1.0, skin_time = 0.0;
  bool skin_rest = false;  // the set moves with the skin: its lattice is the bind pose's (set with kinematic skin)
  // `cut: [shape, ...]` on a box or sphere: boxes and spheres whose points (boundary included) are left out, e.g. a
  // mould's cavity or a hole in a container's floor.
  std::vector<ShapeSpec> cuts;
  SourcePos pos;
};

struct BehaviorUse {
  std::string name;
  double weight = 1.0;
  std::optional<core::Track> track;  // keyframed weight
  SourcePos pos;
};

// A set's initial velocity: a constant, or one expression per axis in the particle's initial x, y, z (m).
struct VelocitySpec {
  std::array<double, 3> constant{};
  std::vector<Expression> expressions;  // empty: the constant
  SourcePos pos;
};

// `pinned: true` (the whole set) or `pinned: {box: {min, max}}` (the set's particles inside the box, bounds included;
// `box` may be a sequence of boxes: two corners of a sheet).
struct PinSpec {
  struct Box {
    std::array<double, 3> min{}, max{};
  };
  bool region = false;
  std::vector<Box> boxes;
  double until = std::numeric_limits<double>::infinity();  // s: the pins go free at this time
  SourcePos pos;
};

// `emit: {from: SHAPE | SET, velocity, rate, start, end}`: particles added to the set while the run goes
// (emitter_spec.cpp; core::EmitterSpec says how).
struct EmitSpec {
  std::optional<ShapeSpec> shape;  // the nozzle, sampled at the spacing
  std::string from_set;            // or: the surface of this set's particles
  SourcePos from_pos;
  std::array<double, 3> velocity{};
  double rate = 0.0;  // particles/s; 0: layers at |velocity| / d
  double start = 0.0;
  double end = std::numeric_limits<double>::infinity();
  SourcePos pos;
};

// `kinematic: {center, axis, angle, offset, box}`: the set (or its particles inside `box`) follows a rigid motion of
// its initial positions: rotation by angle(t) (rad) about axis through center, then translation offset(t) (m); the
// expressions are in t (s). Set by set_motion.cpp.
struct KinematicSpec {
  std::array<double, 3> center{}, axis{0.0, 0.0, 1.0};
  std::optional<Expression> angle;
  std::vector<Expression> offset;  // empty or one per axis
  std::vector<PinSpec::Box> boxes;  // empty: the whole set
  bool skin = false;  // `skin: true`: the set's glTF shape follows its animation, the rigid motion on top
  SourcePos pos;
};

struct SetSpec {
  std::string name;
  ShapeSpec shape;
  bool has_shape = true;  // false: an emitter's set that starts empty
  bool overlaps = false;  // its points are neither thinned by earlier sets nor thin later ones (control particles)
  std::optional<EmitSpec> emit;
  bool boundary = false;
  double density = 1000.0;
  VelocitySpec velocity;
  std::optional<PinSpec> pinned;
  std::optional<KinematicSpec> kinematic;
  std::vector<BehaviorUse> behaviors;
  std::optional<std::vector<std::string>> interacts_with;
  std::vector<SourcePos> interacts_with_pos;
  SourcePos pos;
};

struct BehaviorSpec {
  std::string name;
  std::string plugin;
  SourcePos pos, plugin_pos;
  YAML::Node node;  // the mapping, for property lookup after the plugin is loaded
  const LoadedBehavior* loaded = nullptr;
  std::vector<std::array<double, 3>> values;  // per property of the plugin, after resolve
  std::vector<std::optional<core::Track>> tracks;  // per property: keyframed values
};

// `output: {mesh: {...}}`: a surface mesh per frame of each selected set or behavior (mesh_output.cpp).
struct MeshOutputSpec {
  struct Selection {
    std::string name;
    bool behavior = false;  // a plugin behavior id (fluid): particles of its blended weight >= 0.5; else a set
    SourcePos pos;
  };
  bool enabled = false;
  std::vector<Selection> selections;  // empty: every set that is not a boundary
  bool obj = true, vdb = false;
  double radius = 1.0, voxel = 0.5;  // in particle spacings
  int smoothing = 1;
  SourcePos pos;
};

// `output: {checkpoint: {every_frames: N | every_seconds: S, keep: K}}`: the whole state, written atomically to
// DIR/checkpoint_NNNNNNNNNN.usph (N: steps taken) after every N-th frame, or between steps once S seconds of wall
// clock have passed since the last one; the newest K are kept (checkpoint.cpp).
struct CheckpointSpec {
  bool enabled = false;
  int every_frames = 0;      // > 0: after each N-th frame
  double every_seconds = 0;  // > 0: wall clock, s
  int keep = 2;
  SourcePos pos;
};

// `render: {camera: {...}}`: the camera `usph render` uses (written to run.yaml beside the frames).
struct CameraSpec {
  bool given = false;
  std::string projection = "perspective";  // or orthographic
  std::array<double, 3> position{}, target{}, up{0.0, 0.0, 1.0};
  double fov = 40.0;  // degrees, vertical (perspective); orthographic: the view's height in m is `height`
  double height = 0.0;
};

struct SceneSpec {
  std::filesystem::path file;
  int dimensions = 3;
  double end = 1.0;
  double fps = 30.0;
  double spacing = 0.0;
  double support_factor = 2.0;
  uint32_t kernel = USPH_KERNEL_CUBIC_SPLINE;
  double max_dt = 0.0;  // 0: 1/fps
  double min_dt = 1e-9;
  double cfl = 0.25;
  double max_speed = 0.0;
  double max_rejected_share = 0.25;
  double max_particles = 0.0;  // 0: bounded by the machine's memory only
  SourcePos fps_pos, max_particles_pos;
  std::array<double, 3> period_min{}, period_length{};
  std::filesystem::path output_dir;
  std::string output_format = "vtk";
  MeshOutputSpec mesh;
  CheckpointSpec checkpoint;
  CameraSpec camera;
  std::vector<std::filesystem::path> plugin_paths;
  std::vector<BehaviorSpec> behaviors;
  std::vector<SetSpec> sets;
  bool check_passes = false;  // from `usph run --check-passes`, not from the file
  bool check_writes = false;  // from `usph run --check-writes`
};

// `output` and `render` of the scene settings (output_spec.cpp), and the names `output.mesh` selects, checked once
// the sets and behaviors are known.
void parse_output(const Parser& p, const YAML::Node& out, SceneSpec& scene);
void parse_render(const Parser& p, const YAML::Node& render, SceneSpec& scene);
void check_mesh_selections(const SceneSpec& scene);

// Reads a YAML file; a missing file or a syntax error is a SceneError naming file:line:column.
YAML::Node load_yaml_file(const std::filesystem::path& file, const std::string& what);
SceneSpec parse_scene(const std::filesystem::path& file);
// Loads the referenced plugins (adding the scene's plugin_paths to the loader) and checks properties.
void resolve_scene(SceneSpec& scene, PluginLoader& loader);
std::unique_ptr<core::Simulation> build_simulation(const SceneSpec& scene);

// Particles a shape would hold at spacing d, computed without sampling it (an upper bound for hollow boxes with an
// open top and for spheres); a double, since a typo in the spacing can ask for 10^40.
double shape_particle_bound(const ShapeSpec& shape, int dimensions, double spacing);
// The most particles a set can hold by the scene's end: its shape's, plus what its emitter can add.
double set_particle_bound(const SceneSpec& scene, const SetSpec& set);
// "set count, set count; memory about X": what check_particle_budget weighs, for `usph check`.
std::string particle_budget(const SceneSpec& scene);
// Throws SceneError (at the largest set's shape) when the scene needs more particles than max_particles, than int32
// indices address, or than about 80 % of the machine's memory holds (particle_budget.cpp).
void check_particle_budget(const SceneSpec& scene);
// Throws SceneError (at the shape of the set farthest out) when the sets' shapes span more support radii along a
// non-periodic axis than the neighbor grid addresses, and a behavior of the scene lists neighbors.
void check_grid_extent(const SceneSpec& scene);
// About how many bytes the engine needs per particle (channels, neighbor lists, rollback copies).
inline constexpr double bytes_per_particle_estimate = 500.0;
// The most frames a run may write (end x fps).
inline constexpr double max_frames = 1.0e6;

// Each particle's initial velocity (from the set's constant or expressions) and pin flag (set_motion.cpp): a
// non-finite velocity or a pinned region that holds no particle is a SceneError at the key.
std::vector<std::array<double, 3>> initial_velocities(const SceneSpec& scene, const SetSpec& set,
                                                      const std::vector<std::array<double, 3>>& points);
std::vector<uint8_t> pin_flags(const SceneSpec& scene, const SetSpec& set,
                               const std::vector<std::array<double, 3>>& points);

// Lattice sampling (exposed for tests): particle centres of a shape at spacing d.
std::vector<std::array<double, 3>> sample_shape(const ShapeSpec& shape, int dimensions, double spacing);
// A sheet's points and their count (sheet_shape.cpp).
std::vector<std::array<double, 3>> sample_sheet(const ShapeSpec& sheet, int dimensions, double spacing);
double sheet_particle_bound(const ShapeSpec& sheet, int dimensions, double spacing);

}  // namespace usph::host
