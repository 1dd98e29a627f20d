// libFuzzer harness: any bytes as a would-be plugin file. PluginLoader::screen() reads ELF headers and the usph_v1
// section without loading the file; it must return a status for every input (never crash, never throw).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "plugin_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("usph-fuzz-plugin-" + std::to_string(::getpid()) + ".so");
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  try {
    usph::host::Candidate c;
    (void)usph::host::PluginLoader::screen(file, c);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "screen() threw: %s\n", e.what());
    std::abort();
  }
  return 0;
}
