#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

#include "study/study_spec.h"

namespace sched {

// What runs a study's jobs for the coordinator (sched/coordinator.h): worker processes on this
// machine, MPI ranks, or srun steps inside a Slurm allocation (and a fake in the tests). The
// coordinator decides which job runs where and on how many threads; a launcher only starts,
// resizes, stops and ends workers, and reports what they say and how they ended.

using WorkerId = int;

// Cores that the jobs running in them share: a machine, a node, a rank's CPU set. A job runs in
// one pool; the coordinator never gives a pool's jobs more threads than it has cores.
struct CorePool {
  int cores = 1;
  int slots = 1;  // the jobs it can run at once now (an MPI rank each, say)
};

// What a worker said, or that it ended: everything it said has been reported before its end.
// (One struct rather than a variant of two: GCC 12 warns falsely on moving such a variant.)
struct LauncherEvent {
  WorkerId worker = 0;
  bool ended = false;
  std::string text;  // unless ended: protocol text (sched/protocol.h), whole lines or parts
  // When ended:
  int status = 0;      // its exit status (sched/worker_exit.h), or 128 + the signal that killed it
  std::string ending;  // how, in words: "the worker was killed by signal 9"
  // It was stopped from outside rather than failed (sched/worker_exit.h: stopped_from_outside):
  // its job resumes from its checkpoint without spending an attempt.
  bool stopped_from_outside = false;

  static LauncherEvent output(WorkerId worker, std::string text) {
    LauncherEvent e;
    e.worker = worker;
    e.text = std::move(text);
    return e;
  }
  static LauncherEvent end(WorkerId worker, int status, std::string ending,
                           bool stopped_from_outside) {
    LauncherEvent e;
    e.worker = worker;
    e.ended = true;
    e.status = status;
    e.ending = std::move(ending);
    e.stopped_from_outside = stopped_from_outside;
    return e;
  }
};

class Launcher {
 public:
  virtual ~Launcher() = default;

  // The pools and their free job slots now; the same pools, in the same order, on every call.
  virtual std::vector<CorePool> pools() const = 0;
  // Whether a running job's threads can change (grant()); an srun step keeps the cores it was
  // started on.
  virtual bool resizes_running_jobs() const = 0;

  // Starts `job` in pool `pool` on `threads` engine threads.
  virtual WorkerId start(const study::StudyJob& job, std::size_t pool, int threads) = 0;
  // Where the worker runs, for the database: "local:4711", "mpi rank 3 pid 4711".
  virtual std::string where(WorkerId worker) const = 0;
  // The job's engine threads from now on; false when the grant could not be delivered (the
  // worker keeps what it has).
  virtual bool grant(WorkerId worker, int threads) = 0;
  // Asks the worker to checkpoint its job and stop (it then ends with kWorkerStopped).
  virtual void stop(WorkerId worker) = 0;
  // Ends the worker now: its output broke the protocol and its job has failed.
  virtual void abandon(WorkerId worker) = 0;

  // What workers said and how they ended since the last call, waiting up to `timeout` for the
  // first of it; empty after a timeout or a signal.
  virtual std::vector<LauncherEvent> wait(std::chrono::milliseconds timeout) = 0;

  // No job is left to start and none runs: the launcher lets its workers go.
  virtual void finish() {}
};

}  // namespace sched
