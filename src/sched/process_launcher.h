#pragma once

#include <sys/types.h>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sched/launcher.h"
#include "sched/run_options.h"
#include "sched/thread_grant.h"
#include "study/study_spec.h"

namespace sched {

// Workers as child processes of the coordinator: a crash of one cannot take down the study, and a
// worker dies with its coordinator (PR_SET_PDEATHSIG), leaving no orphan writing files. The
// child runs a command, `drumix worker` (sched/worker_command.h) or `srun ... drumix worker`,
// that speaks the protocol on a pipe; the launcher reads it, sends thread grants over a socket
// pair (sched/thread_grant.h) where the command can take them, stops a worker with SIGTERM and
// abandons one with SIGKILL.
class ProcessLauncher final : public Launcher {
 public:
  // What the forked child runs for a job on `threads` threads.
  struct Command {
    // The program (found on PATH unless a path) and its arguments, for a job started in pool
    // `pool` (an srun launcher's node); `grant_fd` is where the child finds its grants (-1: none).
    std::function<std::vector<std::string>(const study::StudyJob& job, std::size_t pool,
                                           int threads, int grant_fd)>
        argv;
    // The child writes the protocol on its stdout (srun forwards a step's stdout and no other
    // descriptor) instead of on descriptor kProtocolFd.
    bool protocol_on_stdout = false;
    // Grants reach the child (not across srun, whose steps keep the cores they started on).
    bool grants = true;
    // Where a worker of pool `pool` runs, in words, for the database and the log: "local",
    // "srun step on node07".
    std::function<std::string(std::size_t pool)> place = [](std::size_t) { return "local"; };
  };
  // The child's descriptors: the protocol pipe and the grant socket.
  static constexpr int kProtocolFd = 3;
  static constexpr int kGrantFd = 4;

  // Jobs run in `pools` (their cores, and the jobs each can run at once). `runner` (tests)
  // replaces the command: the forked child runs it on the study's job, without exec.
  ProcessLauncher(const study::Study& study, std::vector<CorePool> pools, Command command,
                  double checkpoint_every, JobRunner runner = {});
  ~ProcessLauncher() override;

  std::vector<CorePool> pools() const override;
  bool resizes_running_jobs() const override { return command_.grants; }
  WorkerId start(const study::StudyJob& job, std::size_t pool, int threads) override;
  std::string where(WorkerId worker) const override;
  bool grant(WorkerId worker, int threads) override;
  void stop(WorkerId worker) override;
  void abandon(WorkerId worker) override;
  std::vector<LauncherEvent> wait(std::chrono::milliseconds timeout) override;

 private:
  struct Worker {
    pid_t pid = -1;
    std::size_t pool = 0;
    int fd = -1;                             // the worker's protocol lines
    std::optional<ThreadGrantSender> grant;  // its engine threads
  };
  LauncherEvent reap(WorkerId id);

  const study::Study& study_;
  std::vector<CorePool> pools_;
  Command command_;
  double checkpoint_every_;
  JobRunner runner_;
  std::map<WorkerId, Worker> workers_;
  WorkerId next_id_ = 1;
};

}  // namespace sched
