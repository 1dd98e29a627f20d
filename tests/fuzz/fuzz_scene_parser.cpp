// libFuzzer harness: any bytes as a scene file. parse_scene() must either return a scene or throw SceneError
// (file:line:column: error: ...); any other exception, a crash, a sanitizer report or a hang is a finding.
// The particle budget of a parsed scene is computed too (it must refuse, not allocate, a scene of 10^40 particles).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene.hpp"

namespace {

const std::filesystem::path& scratch() {
  static const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("usph-fuzz-scene-" + std::to_string(::getpid()) + ".yaml");
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  {
    std::ofstream out(scratch(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  try {
    const usph::host::SceneSpec scene = usph::host::parse_scene(scratch());
    usph::host::check_particle_budget(scene);
    (void)usph::host::particle_budget(scene);
  } catch (const usph::host::SceneError& e) {
    // The message must name the file.
    if (std::string(e.what()).rfind(scratch().string(), 0) != 0) {
      std::fprintf(stderr, "scene error without the file name: %s\n", e.what());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "parse_scene threw something other than a SceneError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
