#pragma once

#include <functional>
#include <string>

#include "study/study_spec.h"

namespace sched {

// What a running job and its coordinator say to each other, polled by the job between chunks of
// steps.
struct JobChannel {
  std::function<void(const std::string&)> write;  // protocol lines (sched/protocol.h) out
  std::function<bool()> stop;                     // true: checkpoint and stop now
  // The engine threads the job may use now (>= 1): the coordinator grows a running job when the
  // queue drains (sched/thread_grant.h). Empty: one thread.
  std::function<int()> threads;
};

// Runs one job in a worker and returns its exit status (0 done, 3 failed, 4 stopped), speaking
// through `channel`. The real one is run_job_streaming (sched/worker.h); tests give a fake to
// drive the executors.
using JobRunner = std::function<int(const study::StudyJob& job, const std::string& folder,
                                    double checkpoint_every, const JobChannel& channel)>;

struct RunOptions {
  std::string database;           // empty: results/<study>/study.sqlite
  int jobs = 0;                   // concurrent workers; 0: one per core (`cores` below)
  int retries = 1;                // extra attempts of a failed job
  double checkpoint_every = 5.0;  // simulated seconds between a job's checkpoints; 0: none
  // Threads of each job's engine; 0: the executors share the cores out. The local executor gives
  // each job it starts the cores free then, split among the jobs that can start with it (one
  // each while jobs wait), and once no job waits it shares every core among the running jobs,
  // growing them as others finish. The MPI executor does the same among the ranks of a node.
  int threads_per_job = 0;
  // The cores the local executor shares out; 0: those this process may run on (its CPU
  // affinity, which Slurm's --cpus-per-task and taskset set).
  int cores = 0;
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
