// USPH_TEST_THREADS=n caps this test binary's TBB worker threads at n (unset: every core). The default suite runs
// two validation binaries at once on CI's two cores with n = 1: two binaries of two threads each spent about 18 %
// more wall time waiting on each other's threads (measured on test_rigid beside test_control, 101 s against 83 s).
#include <tbb/global_control.h>

#include <cstdio>
#include <cstdlib>

namespace {

tbb::global_control* limit_from_environment() {
  const char* text = std::getenv("USPH_TEST_THREADS");
  if (text == nullptr || *text == '\0') return nullptr;
  char* end = nullptr;
  const long n = std::strtol(text, &end, 10);
  if (*end != '\0' || n < 1) {
    std::fprintf(stderr, "USPH_TEST_THREADS=%s is not a thread count (a whole number >= 1); using every core\n", text);
    return nullptr;
  }
  // Never destroyed: the limit holds until the process ends, past the static destructors that may still run tasks.
  return new tbb::global_control(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(n));
}

[[maybe_unused]] const tbb::global_control* const limit = limit_from_environment();

}  // namespace
