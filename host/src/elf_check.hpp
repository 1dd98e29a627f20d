// A structural check of an ELF file before boost::dll::library_info reads it: boost trusts the section table
// (fuzzing found undefined behaviour on a header whose sections lie past the end of the file), so every offset,
// size and index it will follow is checked against the file first.
#pragma once

#include <filesystem>
#include <string>

namespace usph::host {

// "" when `file` is a 64-bit little-endian ELF shared object whose section headers, section contents, section
// names and symbol names all lie inside the file; otherwise what is wrong, in words for a loader message.
// Reads the file; never throws for malformed content (an unreadable file is reported, not thrown).
std::string elf_problem(const std::filesystem::path& file);

}  // namespace usph::host
