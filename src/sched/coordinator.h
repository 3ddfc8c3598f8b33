#pragma once

#include "sched/launcher.h"
#include "sched/run_options.h"
#include "study/study_spec.h"

namespace sched {

// Runs every job of the study that is not done through `launcher`, and is the one writer of the
// results database (sched/study_book.h). The one loop of `drumix run`, whatever runs the jobs:
// - it starts queued jobs, largest estimated cost first, in the pool with the most free cores,
//   each on its share of them (study/core_sharing.h), or on --threads-per-job;
// - it records what the workers say; a worker whose line is malformed is abandoned, its job
//   failed;
// - once no job waits, it grows the running jobs onto the cores of those that ended;
// - a job whose worker failed (a crash, SIGKILL) is retried up to `retries` times; one stopped
//   from outside (a SIGTERM to it alone, a preemption) is queued again without spending an
//   attempt;
// - SIGINT/SIGTERM to the coordinator, or a full disk (its own or a job's), stops every running
//   job at a checkpoint, marks it interrupted and returns; the same command resumes.
// A job that was running when an earlier coordinator died continues from its newest valid
// checkpoint. Returns the exit code: 0 all done (or stopped by SIGTERM), 1 some job failed for
// good or the disk is full, 130 stopped by SIGINT.
int run_coordinator(const study::Study& study, const RunOptions& options, Launcher& launcher);

}  // namespace sched
