#include "sched/local_executor.h"

#include "sched/coordinator.h"
#include "sched/process_launcher.h"
#include "sched/usable_cores.h"
#include "sched/worker_command.h"

namespace sched {

int run_study(const study::Study& study, const RunOptions& options) {
  const int cores = options.cores > 0 ? options.cores : usable_cores();
  const int slots = options.jobs > 0 ? options.jobs : cores;
  ProcessLauncher::Command command;
  if (!options.job_runner) {
    command.argv = [&study, &options, program = this_program()](
                       const study::StudyJob& job, std::size_t, int threads, int grant_fd) {
      return worker_command(program, study, job, threads, options.checkpoint_every,
                            ProcessLauncher::kProtocolFd, grant_fd);
    };
  }
  ProcessLauncher launcher(study, {CorePool{cores, slots}}, command, options.checkpoint_every,
                           options.job_runner);
  return run_coordinator(study, options, launcher);
}

}  // namespace sched
