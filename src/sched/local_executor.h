#pragma once

#include <string>

#include "study/study_spec.h"

namespace sched {

struct RunOptions {
  std::string database;           // empty: results/<study>/study.sqlite
  int jobs = 0;                   // concurrent workers; 0: the machine's cores
  int retries = 1;                // extra attempts of a failed job
  double checkpoint_every = 5.0;  // simulated seconds between a job's checkpoints; 0: none
};

// Runs every job of the study that is not done, `jobs` at a time, each in its own child process
// (a crash of one cannot take down the study); this process is the only database writer. A job
// that was running when an earlier coordinator died continues from its newest valid checkpoint
// (or its start), its samples from there on replaced. A failed job is retried up to `retries`
// times. SIGINT/SIGTERM stop the workers, mark their jobs interrupted and return. Returns the exit
// code: 0 all done (or stopped by SIGTERM), 1 some job failed for good, 130 stopped by SIGINT.
int run_study(const study::Study& study, const RunOptions& options);

}  // namespace sched
