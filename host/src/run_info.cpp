#include "run_info.hpp"

#include <cmath>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "output.hpp"

namespace fs = std::filesystem;

namespace usph::host {

RunInfo run_info_of(const SceneSpec& scene) {
  RunInfo r;
  r.scene = scene.file;
  r.dimensions = scene.dimensions;
  r.spacing = scene.spacing;
  r.end = scene.end;
  r.fps = scene.fps;
  for (const auto& s : scene.sets) r.sets.push_back({s.name, s.boundary});
  r.camera = scene.camera;
  for (const auto& b : scene.behaviors) {
    if (!b.loaded || b.plugin != "gravity") continue;
    for (uint32_t k = 0; k < b.loaded->desc.property_count && k < b.values.size(); ++k)
      if (std::string(b.loaded->desc.properties[k].name) == "g") {
        const auto& g = b.values[k];
        const double n = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        if (n > 0) r.up = {-g[0] / n, -g[1] / n, -g[2] / n};
      }
    break;
  }
  return r;
}

void write_run_info(const RunInfo& info, const fs::path& dir) {
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "usph_run" << YAML::Value << 1;
  y << YAML::Key << "scene" << YAML::Value << info.scene.string();
  y << YAML::Key << "dimensions" << YAML::Value << info.dimensions;
  y << YAML::Key << "particle_spacing" << YAML::Value << YAML::Precision(12) << info.spacing;
  y << YAML::Key << "end" << YAML::Value << info.end;
  y << YAML::Key << "fps" << YAML::Value << info.fps;
  y << YAML::Key << "up" << YAML::Value << YAML::Flow << std::vector<double>(info.up.begin(), info.up.end());
  y << YAML::Key << "sets" << YAML::Value << YAML::BeginSeq;
  for (const auto& s : info.sets)
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << s.name << YAML::Key << "boundary"
      << YAML::Value << s.boundary << YAML::EndMap;
  y << YAML::EndSeq;
  if (info.camera.given) {
    const CameraSpec& c = info.camera;
    y << YAML::Key << "camera" << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "projection" << YAML::Value << c.projection;
    y << YAML::Key << "position" << YAML::Value << YAML::Flow << std::vector<double>(c.position.begin(), c.position.end());
    y << YAML::Key << "target" << YAML::Value << YAML::Flow << std::vector<double>(c.target.begin(), c.target.end());
    y << YAML::Key << "up" << YAML::Value << YAML::Flow << std::vector<double>(c.up.begin(), c.up.end());
    y << YAML::Key << "fov" << YAML::Value << c.fov << YAML::Key << "height" << YAML::Value << c.height;
    y << YAML::EndMap;
  }
  y << YAML::EndMap;
  write_file_atomically(dir / "run.yaml",
                        "# usph run: read by `usph render` and tools/paraview/open_run.py\n" + std::string(y.c_str()) + "\n");
}

RunInfo read_run_info(const fs::path& dir) {
  const fs::path file = dir / "run.yaml";
  if (!fs::exists(file))
    throw std::runtime_error(file.string() + " not found: is " + dir.string() +
                             " the output folder of `usph run` (it holds run.yaml, particles.pvd and the frames)?");
  try {
    const YAML::Node y = YAML::LoadFile(file.string());
    RunInfo r;
    if (!y["usph_run"] || y["usph_run"].as<int>() != 1)
      throw std::runtime_error("not a usph run file (usph_run: 1 missing)");
    r.scene = y["scene"].as<std::string>("");
    r.dimensions = y["dimensions"].as<int>();
    r.spacing = y["particle_spacing"].as<double>();
    r.end = y["end"].as<double>();
    r.fps = y["fps"].as<double>();
    if (r.dimensions != 2 && r.dimensions != 3) throw std::runtime_error("dimensions must be 2 or 3");
    if (!(r.spacing > 0.0)) throw std::runtime_error("particle_spacing must be positive");
    if (const YAML::Node up = y["up"])
      for (int a = 0; a < 3; ++a) r.up[size_t(a)] = up[a].as<double>();
    for (const auto& s : y["sets"]) r.sets.push_back({s["name"].as<std::string>(), s["boundary"].as<bool>()});
    if (const YAML::Node c = y["camera"]) {
      CameraSpec& cam = r.camera;
      cam.given = true;
      cam.projection = c["projection"].as<std::string>();
      for (int a = 0; a < 3; ++a) {
        cam.position[size_t(a)] = c["position"][a].as<double>();
        cam.target[size_t(a)] = c["target"][a].as<double>();
        cam.up[size_t(a)] = c["up"][a].as<double>();
      }
      cam.fov = c["fov"].as<double>();
      cam.height = c["height"].as<double>();
    }
    return r;
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file.string() + ": malformed run file: " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
}

}  // namespace usph::host
