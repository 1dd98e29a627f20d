// The process's allocator policy for a simulation run (usph and the benchmarks set it first thing in main).
#pragma once

namespace usph::host {

// glibc malloc: blocks of 16 MiB and more are always mapped on their own, so a freed large block (a setup
// temporary, a buffer outgrown) goes back to the system. By default glibc raises that threshold after each such
// free, up to 32 MiB, and later large blocks then come from the heap, which keeps what was freed: on the
// 1M-particle dam break that held about 35 bytes per fluid particle of the peak resident set. (At 1 MiB the gain
// was 6 bytes more, but surface meshing, which frees and takes many blocks of a few MiB, ran about 15 % slower.)
// A MALLOC_MMAP_THRESHOLD_ in the environment wins. Call it before any thread starts (not thread-safe).
void return_large_blocks_to_the_system();

}  // namespace usph::host
