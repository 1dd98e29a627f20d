#include "allocator_policy.hpp"

#include <cstdlib>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace usph::host {

void return_large_blocks_to_the_system() {
#if defined(__GLIBC__)
  // A user's own MALLOC_MMAP_THRESHOLD_ wins. A fixed threshold also turns off glibc's dynamic adjustment of it.
  if (!std::getenv("MALLOC_MMAP_THRESHOLD_")) mallopt(M_MMAP_THRESHOLD, 16 << 20);
#endif
}

}  // namespace usph::host
