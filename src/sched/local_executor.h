#pragma once

#include <functional>
#include <string>

#include "study/study_spec.h"

namespace sched {

// Runs one job in a worker and returns its exit status (0 done, 3 failed, 4 stopped): speaks the
// protocol of sched/protocol.h through `write` and polls `stop` between chunks of work. The real
// one is run_job_streaming (sched/worker.h); tests give a fake to drive the executors.
using JobRunner = std::function<int(
    const study::StudyJob& job, const std::string& folder, double checkpoint_every,
    const std::function<void(const std::string&)>& write, const std::function<bool()>& stop)>;

struct RunOptions {
  std::string database;           // empty: results/<study>/study.sqlite
  int jobs = 0;                   // concurrent workers; 0: the machine's cores
  int retries = 1;                // extra attempts of a failed job
  double checkpoint_every = 5.0;  // simulated seconds between a job's checkpoints; 0: none
  // Threads of each job's engine; 0: the local executor shares the machine's cores out (each
  // job it starts gets the cores free then, split among the jobs that can start with it: one
  // each while jobs wait, more at a study's tail), the MPI executor gives each rank one.
  int threads_per_job = 0;
  JobRunner job_runner;  // empty: the drum job itself (run_job_streaming)
};

// Runs every job of the study that is not done, `jobs` at a time, each in its own child process
// (a crash of one cannot take down the study); this process is the only database writer. A job
// that was running when an earlier coordinator died continues from its newest valid checkpoint
// (or its start), its samples from there on replaced. A failed job is retried up to `retries`
// times. SIGINT/SIGTERM stop the workers, mark their jobs interrupted and return. Returns the exit
// code: 0 all done (or stopped by SIGTERM), 1 some job failed for good, 130 stopped by SIGINT.
int run_study(const study::Study& study, const RunOptions& options);

}  // namespace sched
