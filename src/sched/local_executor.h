#pragma once

#include "sched/run_options.h"
#include "study/study_spec.h"

namespace sched {

// `drumix run` on one machine: the coordinator (sched/coordinator.h) over worker processes
// (sched/process_launcher.h), each a `drumix worker` (sched/worker_command.h) on its share of the
// cores this process may run on (`options.cores`). Returns the exit code.
int run_study(const study::Study& study, const RunOptions& options);

}  // namespace sched
