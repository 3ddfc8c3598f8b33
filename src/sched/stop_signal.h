#pragma once

#include <csignal>

namespace sched {

// The signals that stop a run, SIGINT and SIGTERM, as a set: `drumix` holds them back from the
// start of main() until `run` has installed its handlers (install_stop_handlers releases them).
sigset_t stop_signal_set();

// SIGINT and SIGTERM ask a study run to stop: workers checkpoint, jobs are marked interrupted and
// the run exits 0 (SIGTERM, as Slurm sends before a time limit) or 130 (SIGINT). The handlers are
// installed by `drumix run` before it reads anything, so a signal at any moment, even while the
// study loads, gets that clean stop instead of the default death (exit 143).
void install_stop_handlers();

// The signal received (SIGINT or SIGTERM), or 0 while none came.
int stop_signal();

}  // namespace sched
