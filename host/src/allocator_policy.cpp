#include "allocator_policy.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace usph::host {

void return_large_blocks_to_the_system() {
#if defined(__GLIBC__)
  // A fixed threshold also turns off glibc's dynamic adjustment of it.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
#endif
}

}  // namespace usph::host
