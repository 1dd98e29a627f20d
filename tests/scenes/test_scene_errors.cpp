// `usph check` on malformed scenes: exit status 2 and exactly one "file:line:column: error: ..." line.
// Each tests/scenes/errors/*.yaml starts with "# expect: <the complete expected line>"; in it ${USPH_PLUGIN_DIR}
// stands for the build tree's plugin folder (the only search-path entry, since USPH_PLUGIN_PATH is unset) and
// ${AVAILABLE_BEHAVIORS} for the behavior ids found there, which grow as plugins are added to the tree.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../common/command.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path scenes_dir = fs::path(USPH_SOURCE_DIR) / "tests" / "scenes";

using test_support::CommandResult;

// Runs `usph ARGS` from `dir` (so the scene path it prints is the relative one we pass) with no
// USPH_PLUGIN_PATH, so the plugin search path is the build tree's plugin folder alone.
CommandResult run_usph(const fs::path& dir, const std::string& args) {
  return test_support::run_command("cd '" + dir.string() + "' && env -u USPH_PLUGIN_PATH '" USPH_EXE "' " + args);
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = 0; (at = s.find(from, at)) != std::string::npos; at += to.size()) s.replace(at, from.size(), to);
  return s;
}

// The behavior ids the loader reports as available, in its order: by plugin file, then by id within a file.
std::string available_behaviors() {
  const CommandResult r = run_usph(scenes_dir, "plugins --json");
  const std::regex entry(R"re("id": "([^"]*)", "version": "[^"]*", "library": "[^"]*", "file": "([^"]*)")re");
  std::vector<std::pair<std::string, std::string>> found;  // (file, id)
  for (auto it = std::sregex_iterator(r.output.begin(), r.output.end(), entry); it != std::sregex_iterator(); ++it)
    found.emplace_back((*it)[2], (*it)[1]);
  std::sort(found.begin(), found.end());
  std::string ids;
  for (const auto& f : found) ids += (ids.empty() ? "" : " ") + f.second;
  return ids;
}

// The expectation in the file's first line, "# expect: ...", with the placeholders substituted.
std::string expected_line(const fs::path& file) {
  std::ifstream in(file);
  std::string first;
  std::getline(in, first);
  const std::string tag = "# expect: ";
  if (first.rfind(tag, 0) != 0) return "<" + file.filename().string() + " has no '# expect: ' first line>";
  std::string line = replace_all(first.substr(tag.size()), "${USPH_PLUGIN_DIR}", USPH_PLUGIN_DIR);
  if (line.find("${AVAILABLE_BEHAVIORS}") != std::string::npos)
    line = replace_all(line, "${AVAILABLE_BEHAVIORS}", available_behaviors());
  return line;
}

// One file per fault; the name says which fault.
const std::vector<std::string> error_scenes = {
    "unknown_key",                   // did-you-mean on a scene key
    "wrong_type_number",             // a word where a number goes
    "wrong_type_vector",             // a scalar where a vector goes
    "wrong_vector_length",           // a 3-vector in a 2D scene
    "wrong_type_bool",               // neither true nor false
    "out_of_range_cfl",              // above the (0, 1] range
    "out_of_range_dimensions",       // neither 2 nor 3
    "out_of_range_spacing",          // the open lower bound 0 itself
    "out_of_range_weight",           // behavior weight above 1
    "missing_plugin",                // a plugin id no plugin provides, with did-you-mean and the search path
    "shape_neither_box_nor_sphere",  // a shape with no geometry
    "shape_both_box_and_sphere",     // a shape with two geometries
    "shape_box_max_not_above_min",   // a box of zero height
    "shape_holds_no_particle",       // a sphere smaller than one lattice cell
    "unknown_behavior_in_set",       // a set naming an undefined behavior, with did-you-mean
    "unknown_interacts_with_set",    // interacts_with naming an undefined set, with did-you-mean
    "boundary_set_with_behaviors",   // a static boundary given behaviors
    "invalid_yaml",                  // a YAML syntax error
    "missing_required_key",          // no particle_spacing
    "missing_sets",                  // no sets at all
    "top_level_not_a_mapping",       // a sequence as the document
    "unknown_kernel",                // did-you-mean on a kernel name
    "periodic_z_in_2d",              // a z period in a 2D scene
    "gravity_out_of_range",          // a plugin property outside its declared range
    "gravity_unknown_property",      // a plugin property typo, with did-you-mean
    "gravity_wrong_type",            // a plugin vec3 property given a word
    "track_keys_not_increasing",     // a weight track whose driver values go back
    "track_weight_out_of_range",     // a keyframed weight above 1
    "track_unknown_interpolation",   // did-you-mean on an interpolation name
    "track_on_vector_property",      // a track on a vec3 property
    "dfsph_zero_tolerance",          // a DFSPH tolerance of 0 (must be > 0)
    "dfsph_zero_iterations",         // DFSPH max_iterations below 1
    "max_particles_exceeded",        // more particles than the scene's max_particles, counted before sampling
    "too_many_frames",               // end x fps above a million frames
    "pinned_box_holds_no_particle",  // a pinned region outside the set's shape
    "velocity_expression_unknown_name",  // a bad token in a quoted expression: the column points at it
    "velocity_expression_z_in_2d",   // z in a 2D scene's velocity expression
    "velocity_expression_not_finite",  // sqrt of a negative number at some particle
    "heat_capacity_zero",            // heat_capacity must be > 0
    "elastic_poisson_ratio_half",    // nu = 0.5 (incompressible) is outside [0, 0.499]
    "elastic_youngs_modulus_zero",   // E must be > 0
    "rigid_set_of_one_particle",     // one body per set: a body needs at least 2 particles
    "rigid_rest_density_zero",       // a body needs mass
    "sand_friction_angle_90",        // the friction angle must be below 90 degrees
    "mesh_in_2d",                    // surface meshes are 3D only
    "mesh_unknown_set",              // a mesh of a set the scene does not define, with a did-you-mean
    "mesh_voxel_too_coarse",         // OpenVDB skips spheres under 1.5 voxels
    "camera_at_target",              // a camera must look somewhere
    "set_inside_earlier_sets",       // a set whose shape earlier sets hold entirely
    "pinned_without_box_or_until",   // pinned: {} says neither where nor until when
    "checkpoint_both_triggers",      // every_frames and every_seconds together
    "checkpoint_no_trigger",         // a checkpoint that says neither when
    "checkpoint_keep_zero",          // keep at least one
    "mesh_voxel_too_fine",           // a voxel far below the spacing: memory and time by 1/voxel^2
    "grid_extent_too_large",         // sets 100 km apart at a 2 mm support: more cells than the grid addresses
    "sheet_zero_extent",             // a sheet of size 0 along v holds no cloth
    "sheet_parallel_directions",     // u and v along one line span no rectangle
    "sheet_v_in_2d",                 // a 2D scene's sheet is a line: no v
    "sheet_zero_direction",          // u = [0, 0] is no direction
    "pinned_box_sequence_empty",     // pinned: {box: []} pins nothing
    "emit_without_from",             // an emitter needs its sites
    "emit_layers_without_velocity",  // layers every d / |v| need a v
    "emit_from_unknown_set",         // a source set the scene does not define, with a did-you-mean
    "emit_from_itself",              // a set emitting from its own particles would run away
    "emit_into_rigid_set",           // a body is fixed at setup
    "emit_end_before_start",         // an emitter that ends before it starts
    "kinematic_angle_uses_x",        // a motion is a function of t alone
    "kinematic_without_motion",      // neither angle nor offset
    "tube_in_2d",                    // a tube is 3D
    "gltf_missing_file",             // a mesh file that is not there
    "gltf_not_gltf",                 // a mesh file of another format
    "gltf_unreadable",               // a .gltf that assimp cannot read (assimp's reason quoted)
    "gltf_unknown_animation",        // the animation names of the file listed
    "gltf_in_2d",                    // a glTF shape is 3D
    "skin_without_gltf",             // skin: true moves a glTF shape only
    "too_many_instances",            // a 65th instance of one plugin behavior (ABI 1.6 gives each a bit)
    "shape_cut_not_a_sequence",      // cut: one mapping instead of a sequence of shapes
    "shape_cut_entry_not_box_or_sphere",  // a sheet among the cuts
    "shape_cut_on_sheet",            // a sheet is one particle thick: nothing to cut
    "shape_cut_whole_shape",         // a cut that leaves out every point
    "max_rejected_share_zero",       // the rejected share that stops a run is in (0, 1]
    "track_driver_on_request_channel",  // DFSPH's warm start exists only on request (ABI 1.7): no driver
};

class MalformedScene : public ::testing::TestWithParam<std::string> {};

TEST_P(MalformedScene, CheckPrintsExactErrorLineAndExits2) {
  const std::string name = GetParam() + ".yaml";
#ifndef USPH_HAVE_MESH
  // A build without OpenVDB refuses every mesh key with its own message (that build's concern, not these scenes').
  if (name.rfind("mesh_", 0) == 0) GTEST_SKIP() << "built without surface meshes (USPH_MESH=OFF)";
#endif
  const fs::path dir = scenes_dir / "errors";
  ASSERT_TRUE(fs::exists(dir / name)) << dir / name;
  const CommandResult r = run_usph(dir, "check " + name);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(r.output, expected_line(dir / name) + "\n");
}

INSTANTIATE_TEST_SUITE_P(Errors, MalformedScene, ::testing::ValuesIn(error_scenes),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

// A new error scene dropped into the folder must be listed above, or it would silently go untested.
TEST(SceneErrorFiles, EveryErrorSceneIsListedInTheTest) {
  for (const auto& e : fs::directory_iterator(scenes_dir / "errors")) {
    if (e.path().extension() != ".yaml") continue;
    const std::string stem = e.path().stem().string();
    EXPECT_NE(std::find(error_scenes.begin(), error_scenes.end(), stem), error_scenes.end())
        << stem << ".yaml is not in error_scenes";
  }
}

TEST(SceneCheck, MissingFileExits2WithCannotOpen) {
  const CommandResult r = run_usph(scenes_dir / "errors", "check no_such_scene.yaml");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(r.output, "no_such_scene.yaml: error: cannot open the scene file\n");
}

TEST(SceneCheck, ValidSceneExits0AndSummarises) {
  const CommandResult r = run_usph(scenes_dir / "valid", "check gravity_block.yaml");
  EXPECT_EQ(r.status, 0) << r.output;
  // 0.4 x 0.3 m at 0.1 m spacing: 4 x 3 lattice points.
  EXPECT_EQ(r.output, "gravity_block.yaml: ok: 2D, 12 particles in 1 sets, 1 behaviors, end 0.5 s\n"
                      "  particles per set (hollow boxes with an open top, and cut shapes, counted whole): block 12; memory about 6 kB "
                      "(about 500 B per particle)\n");
}

// A typo in the spacing (10^12 particles, or 10^41) is refused from the counts alone, before anything is allocated:
// the command answers at once with the set, the count and the memory instead of growing to gigabytes.
TEST(SceneCheck, ASpacingThatNoMemoryHoldsIsRefusedBeforeSampling) {
  for (const char* spacing : {"0.0001", "0.01e-12"}) {
    const fs::path dir = fs::path(testing::TempDir());
    const std::string name = std::string("huge_") + (spacing[3] == '1' ? "a" : "b") + ".yaml";
    std::ifstream in(fs::path(USPH_SOURCE_DIR) / "examples" / "scenes" / "dambreak3d_bench.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), {});
    text.replace(text.find("particle_spacing: 0.02"), 22, std::string("particle_spacing: ") + spacing);
    std::ofstream(dir / name) << text;
    const CommandResult r = run_usph(dir, "check " + name);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_EQ(r.output.rfind(name + ":17:12: error: set 'cube' would hold ", 0), 0u) << r.output;
    EXPECT_NE(r.output.find(" particles at particle_spacing "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("of memory can hold; raise particle_spacing or shrink the shape\n"), std::string::npos)
        << r.output;
  }
}

TEST(SceneCheck, ShippedExampleScenesAreValid) {
  const fs::path dir = fs::path(USPH_SOURCE_DIR) / "examples" / "scenes";
  int checked = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    const std::string name = e.path().filename().string();
    const CommandResult r = run_usph(dir, "check " + name);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.rfind(name + ": ok: ", 0), 0u) << r.output;
    ++checked;
  }
  EXPECT_GT(checked, 0) << "no scenes in " << dir;
}

}  // namespace

// Every scene shipped in examples/scenes checks clean with the plugins of this build: exit 0 and an "ok:" line.
TEST(ShippedScenes, EveryExampleSceneChecksClean) {
  const fs::path dir = fs::path(USPH_SOURCE_DIR) / "examples" / "scenes";
  int checked = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    const CommandResult r = run_usph(dir, "check " + e.path().filename().string());
    EXPECT_EQ(r.status, 0) << e.path().filename() << ": " << r.output;
    EXPECT_EQ(r.output.rfind(e.path().filename().string() + ": ok:", 0), 0u) << r.output;
    ++checked;
  }
  EXPECT_GE(checked, 10);
}
