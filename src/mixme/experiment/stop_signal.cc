#include "mixme/experiment/stop_signal.h"

#include <atomic>
#include <csignal>

namespace mixme {
namespace {

std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "signal handler needs a lock-free atomic");

// The first signal asks for a clean stop; a second one (the user insisting) terminates at
// once with the default action. Only async-signal-safe calls here.
extern "C" void on_stop_signal(int sig) {
  if (g_stop_signal.load(std::memory_order_relaxed) != 0) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_stop_signal.store(sig, std::memory_order_relaxed);
}

}  // namespace

void install_stop_handlers() {
  g_stop_signal.store(0);
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int stop_signal() { return g_stop_signal.load(std::memory_order_relaxed); }

void request_stop(int sig) { g_stop_signal.store(sig, std::memory_order_relaxed); }

int exit_code_for_signal(int sig) { return 128 + sig; }

}  // namespace mixme
