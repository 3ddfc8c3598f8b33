#include "sched/srun_executor.h"

#include <fmt/format.h>

#include <cstdlib>

#include "sched/coordinator.h"
#include "sched/process_launcher.h"
#include "sched/slurm_allocation.h"
#include "sched/worker_command.h"

namespace sched {

int run_study_srun(const study::Study& study, const RunOptions& options) {
  const std::vector<SlurmNode> nodes = slurm_allocation();
  std::vector<CorePool> pools;
  for (const SlurmNode& node : nodes) pools.push_back(CorePool{node.cpus, node.cpus});
  // Memory: a step asks for its share of the job's memory per CPU where the allocation sets one
  // (otherwise a step may be given all of the node's, and the next one waits for it).
  const char* memory_per_cpu = std::getenv("SLURM_MEM_PER_CPU");
  ProcessLauncher::Command command;
  command.protocol_on_stdout = true;  // srun forwards the step's standard output
  command.grants = false;
  command.place = [&nodes](std::size_t pool) { return "srun step on " + nodes.at(pool).name; };
  command.argv = [&study, &options, &nodes, memory_per_cpu, program = this_program()](
                     const study::StudyJob& job, std::size_t pool, int threads, int) {
    std::vector<std::string> argv = {"srun",
                                     "--nodes=1",
                                     "--ntasks=1",
                                     fmt::format("--cpus-per-task={}", threads),
                                     "--exact",
                                     fmt::format("--nodelist={}", nodes.at(pool).name),
                                     "--input=none",
                                     "--kill-on-bad-exit=1",
                                     fmt::format("--job-name=drumix:{}", job.id())};
    if (memory_per_cpu != nullptr) argv.push_back(fmt::format("--mem-per-cpu={}", memory_per_cpu));
    for (const std::string& a :
         worker_command(program, study, job, threads, options.checkpoint_every, 1, -1)) {
      argv.push_back(a);
    }
    return argv;
  };
  ProcessLauncher launcher(study, pools, command, options.checkpoint_every);
  return run_coordinator(study, options, launcher);
}

}  // namespace sched
