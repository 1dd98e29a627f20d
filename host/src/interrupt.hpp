// Ctrl-C and SIGTERM during `usph run`: the first one asks the run to stop between steps (it writes a checkpoint,
// the summary line and how to resume, then exits non-zero); a second one ends the process at once.
//
// Thread-safety: the flag is written by the signal handler and read by the simulation's driving thread.
#pragma once

#include <atomic>

namespace usph::host {

class InterruptGuard {
 public:
  // Installs the handlers for SIGINT and SIGTERM; the destructor puts the previous ones back.
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  // Raised by a signal, or by the run itself to pause between steps (a checkpoint by the wall clock).
  static std::atomic<bool>& pause_flag();
  // The signal received (SIGINT, SIGTERM), or 0.
  static int signal_received();
};

}  // namespace usph::host
