#include "optimize/stop.hpp"

#include <atomic>
#include <csignal>

#include "optimize/solver.hpp"

namespace stepsynth::optimize {

namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free, "the stop flag is set from a signal handler");
static_assert(std::atomic<int>::is_always_lock_free, "the stop signal is set from a signal handler");

/// The first SIGINT or SIGTERM asks for a stop; a second one (of either kind)
/// while the request is pending does what the signal normally does.
extern "C" void HandleStopSignal(int signo) {
  if (g_stop.load()) {
    std::signal(signo, SIG_DFL);
    std::raise(signo);
    return;
  }
  g_signal.store(signo);
  g_stop.store(true);
}

}  // namespace

bool StopRequested() noexcept { return g_stop.load(std::memory_order_relaxed); }
int StopSignal() noexcept { return g_signal.load(); }
int InterruptedExitStatus() noexcept {
  const int signo = g_signal.load();
  return signo == 0 ? 0 : 128 + signo;
}

void RequestStop() { g_stop.store(true); }
void ResetStop() {
  g_signal.store(0);
  g_stop.store(false);
}

void InstallInterruptHandler() {
  struct sigaction action {};
  action.sa_handler = HandleStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace stepsynth::optimize
