#include "elf_check.hpp"

#include <elf.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace usph::host {

namespace {

// Whether [offset, offset + size) lies in a file of `total` bytes, without overflow.
bool inside(uint64_t offset, uint64_t size, uint64_t total) { return offset <= total && size <= total - offset; }

template <class T>
T at(const std::string& bytes, uint64_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof v);
  return v;
}

}  // namespace

std::string elf_problem(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "cannot be read";
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  const uint64_t total = bytes.size();
  if (total < sizeof(Elf64_Ehdr) || std::memcmp(bytes.data(), ELFMAG, SELFMAG) != 0) return "not ELF, empty or truncated";
  if (uint8_t(bytes[EI_CLASS]) != ELFCLASS64 || uint8_t(bytes[EI_DATA]) != ELFDATA2LSB)
    return "an ELF file for another kind of machine (not 64-bit little-endian)";
  const auto eh = at<Elf64_Ehdr>(bytes, 0);
  if (eh.e_type != ET_DYN) return "an ELF file that is not a shared library (type " + std::to_string(eh.e_type) + ")";
  if (eh.e_shnum == 0 || eh.e_shentsize != sizeof(Elf64_Shdr) || eh.e_shstrndx >= eh.e_shnum ||
      !inside(eh.e_shoff, uint64_t(eh.e_shnum) * sizeof(Elf64_Shdr), total))
    return "a damaged ELF file (its section table lies outside the file)";
  std::vector<Elf64_Shdr> sections(eh.e_shnum);
  for (uint16_t k = 0; k < eh.e_shnum; ++k) sections[k] = at<Elf64_Shdr>(bytes, eh.e_shoff + uint64_t(k) * sizeof(Elf64_Shdr));
  for (const auto& s : sections)
    if (s.sh_type != SHT_NOBITS && !inside(s.sh_offset, s.sh_size, total))
      return "a damaged ELF file (a section lies outside the file)";
  const Elf64_Shdr& names = sections[eh.e_shstrndx];
  if (names.sh_type == SHT_NOBITS || names.sh_size == 0) return "a damaged ELF file (no section names)";
  for (const auto& s : sections)
    if (s.sh_name >= names.sh_size) return "a damaged ELF file (a section name lies outside the name table)";
  // Symbol tables: whole entries, a string table they link to, names inside it.
  for (const auto& s : sections) {
    if (s.sh_type != SHT_SYMTAB && s.sh_type != SHT_DYNSYM) continue;
    if (s.sh_entsize != sizeof(Elf64_Sym) || s.sh_size % sizeof(Elf64_Sym) != 0 || s.sh_link >= eh.e_shnum)
      return "a damaged ELF file (a symbol table with bad entries)";
    const Elf64_Shdr& strings = sections[s.sh_link];
    if (strings.sh_type == SHT_NOBITS || strings.sh_size == 0) return "a damaged ELF file (a symbol table without names)";
    for (uint64_t off = s.sh_offset; off < s.sh_offset + s.sh_size; off += sizeof(Elf64_Sym)) {
      const auto sym = at<Elf64_Sym>(bytes, off);
      if (sym.st_name >= strings.sh_size) return "a damaged ELF file (a symbol name lies outside its string table)";
    }
  }
  return "";
}

}  // namespace usph::host
