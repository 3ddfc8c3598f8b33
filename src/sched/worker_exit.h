#pragma once

namespace sched {

// How a worker (a forked `drumix run` process, or an MPI rank's job) ends, as the coordinator
// reads it: the worker's exit status, or the code an MPI rank sends back.
enum WorkerExit : int {
  kWorkerDone = 0,
  kWorkerFailed = 3,           // the job failed; the worker's Failed line says why
  kWorkerStopped = 4,          // asked to stop (SIGTERM), it checkpointed and stopped
  kWorkerLostCoordinator = 5,  // its pipe to the coordinator broke: nobody wants its results
  kWorkerOrphaned = 6,         // the coordinator died before the worker started its job
  kWorkerAbandoned = 7,  // (an MPI rank) told to drop its job, whose output broke the protocol
};

// Whether a worker that ended with this wait(2) status was stopped from outside rather than
// failed: it stopped at a checkpoint when asked to, or was killed by SIGTERM, SIGINT or SIGHUP
// (a user, a scheduler's preemption, a closed terminal). Its job resumes from its checkpoint and
// spends no attempt. A crash (SIGSEGV, SIGABRT, ...) and SIGKILL (the kernel's out-of-memory
// killer among others) are failures, so that a job that keeps dying cannot loop forever.
bool stopped_from_outside(int wait_status);

}  // namespace sched
