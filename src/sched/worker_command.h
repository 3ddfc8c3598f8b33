#pragma once

#include <string>
#include <vector>

#include "study/study_spec.h"

namespace sched {

// `drumix worker STUDY.json --job ID [--threads T] [--checkpoint-every S] [--protocol-fd N]
// [--grant-fd N]`: the entry point of a worker process. It runs one job of the study, in the
// job's folder, and streams the protocol of sched/protocol.h on descriptor N (1: its standard
// output, which srun forwards); the coordinator that started it is the one that records it.
// Its grants of engine threads arrive on the grant descriptor (sched/thread_grant.h), if any.
// SIGTERM: the job checkpoints and stops (exit status 4); SIGINT is left to the coordinator.

// This program's own path, for a coordinator that starts its workers as `drumix worker`.
std::string this_program();

// The arguments of `drumix worker` for a job of the study (`grant_fd` -1: none).
std::vector<std::string> worker_command(const std::string& program, const study::Study& study,
                                        const study::StudyJob& job, int threads,
                                        double checkpoint_every, int protocol_fd, int grant_fd);

// The worker's side: loads the study, finds the job and runs it (sched/worker.h), then exits
// with its status. A study that no longer holds the job (the file was edited under a running
// study) fails the job with a message saying so.
[[noreturn]] void run_worker_command(const std::string& study_file, const std::string& job_id,
                                     int threads, double checkpoint_every, int protocol_fd,
                                     int grant_fd);

}  // namespace sched
