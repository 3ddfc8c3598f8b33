#include "sched/worker_exit.h"

#include <sys/wait.h>

#include <csignal>

namespace sched {

bool stopped_from_outside(int wait_status) {
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status) == kWorkerStopped;
  if (!WIFSIGNALED(wait_status)) return false;
  const int signal = WTERMSIG(wait_status);
  return signal == SIGTERM || signal == SIGINT || signal == SIGHUP;
}

}  // namespace sched
