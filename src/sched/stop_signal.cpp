#include "sched/stop_signal.h"

#include <csignal>

namespace sched {

namespace {
volatile std::sig_atomic_t g_signal = 0;
void on_signal(int signal) { g_signal = signal; }
}  // namespace

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  // Held back since main() began (cli/main.cpp): one sent meanwhile is delivered now.
  const sigset_t stop_signals = stop_signal_set();
  sigprocmask(SIG_UNBLOCK, &stop_signals, nullptr);
}

sigset_t stop_signal_set() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

int stop_signal() { return g_signal; }

}  // namespace sched
