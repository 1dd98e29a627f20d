// Signal handling for `usph run` (interrupt.hpp). The handler only stores into lock-free atomics.
#include "interrupt.hpp"

#include <csignal>

namespace usph::host {

namespace {
std::atomic<bool> pause{false};
std::atomic<int> received{0};
struct sigaction previous_int, previous_term;

extern "C" void on_signal(int sig) {
  // A second signal: the user wants out now; the default action ends the process.
  if (received.exchange(sig) != 0) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  pause.store(true);
}
}  // namespace

InterruptGuard::InterruptGuard() {
  struct sigaction sa {};
  sa.sa_handler = &on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &previous_int);
  sigaction(SIGTERM, &sa, &previous_term);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
}

std::atomic<bool>& InterruptGuard::pause_flag() { return pause; }
int InterruptGuard::signal_received() { return received.load(); }

}  // namespace usph::host
