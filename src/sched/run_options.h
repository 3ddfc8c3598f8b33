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
  // queue drains (study/core_sharing.h). Empty: one thread.
  std::function<int()> threads;
};

// Runs one job in a worker and returns its exit status (sched/worker_exit.h), speaking through
// `channel`. The real one is run_job_streaming (sched/worker.h); tests give a fake job to drive
// the real launchers (worker processes, MPI ranks) without running the DEM.
using JobRunner = std::function<int(const study::StudyJob& job, const std::string& folder,
                                    double checkpoint_every, const JobChannel& channel)>;

struct RunOptions {
  std::string database;           // empty: results/<study>/study.sqlite
  int jobs = 0;                   // concurrent jobs; 0: one per core (`cores` below)
  int retries = 1;                // extra attempts of a failed job
  double checkpoint_every = 5.0;  // simulated seconds between a job's checkpoints; 0: none
  // Threads of each job's engine; 0: the coordinator shares the cores out (study/core_sharing.h):
  // each job it starts gets the cores free then, split among the jobs that can start with it
  // (one each while jobs wait), and once no job waits every core goes to the running jobs,
  // which grow as others finish.
  int threads_per_job = 0;
  // The cores the local launcher shares out; 0: those this process may run on (its CPU
  // affinity, which Slurm's --cpus-per-task and taskset set).
  int cores = 0;
  // The worker processes run this instead of `drumix worker` (tests: a fake job in the forked
  // child, or in an MPI rank). Empty: the drum job.
  JobRunner job_runner;
};

}  // namespace sched
