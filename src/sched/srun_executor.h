#pragma once

#include "sched/run_options.h"
#include "study/study_spec.h"

namespace sched {

// `drumix run --launcher srun` inside a Slurm allocation (an sbatch script, salloc): the
// coordinator (sched/coordinator.h) runs in the batch step and starts each job as a step of its
// own on free cores, `srun --nodes=1 --ntasks=1 --cpus-per-task=T --exact --nodelist=NODE drumix
// worker ...`, which is how clusters want many-job sweeps packed into one allocation. No MPI is
// needed. Each node of the allocation is a pool of its CPUs; a job's threads are fixed when its
// step starts (a step keeps its cores), so a job starts on its share of the free cores, no more
// than its size pays for (study/makespan.h: default_thread_count). A node lost mid-study costs
// only the jobs running on it: their steps fail and the jobs are retried, each resuming from its
// newest checkpoint. Returns the exit code.
int run_study_srun(const study::Study& study, const RunOptions& options);

}  // namespace sched
