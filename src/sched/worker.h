#pragma once

#include <functional>
#include <string>

#include "sched/run_options.h"
#include "study/study_spec.h"

namespace sched {

// A study job run in a child process. The child writes its results into the job's folder
// (samples.csv, snapshots, pictures) and streams them to the coordinator as lines on `fd`, in the
// protocol of sched/protocol.h (samples, sample time complete, progress, done, failed, resumed,
// remarks, checkpoints). The job continues from its newest valid checkpoint.h5 (or
// checkpoint.prev.h5) in `folder` and writes one every `checkpoint_every` simulated seconds (0:
// never) and when stopped. A SIGTERM stops the job between chunks of steps after a checkpoint
// (exit status 4, no "done" line). The job starts on `threads` engine threads and takes the
// grants that come on `grant_fd` (sched/thread_grant.h; -1: none). `runner` replaces the drum job
// (tests); empty: the drum job.
[[noreturn]] void run_worker(const study::StudyJob& job, const std::string& folder, int fd,
                             int grant_fd, double checkpoint_every, const JobRunner& runner,
                             int threads);

// A worker that cannot run its job at all (its program did not start, its study no longer holds
// it): the protocol's Failed line with `message` on `fd`, then exit status kWorkerFailed.
[[noreturn]] void fail_worker(int fd, const std::string& message);

// The drum job, in this process (an MPI rank, or run_worker's child): returns the exit status
// (0 done, 3 failed, 4 stopped). The channel's `write` receives each protocol line; `stop` and
// `threads` are polled between chunks of steps.
int run_job_streaming(const study::StudyJob& job, const std::string& folder,
                      double checkpoint_every, const JobChannel& channel);

}  // namespace sched
