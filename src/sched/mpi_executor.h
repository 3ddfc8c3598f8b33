#pragma once

#include "sched/run_options.h"

namespace sched {

// True when this process was started by mpirun/srun with more than one rank (Open MPI's or PMIx's
// environment says so); drumix then runs the study with run_study_mpi.
bool launched_with_several_ranks();

// `mpirun -n P drumix run STUDY.json`: rank 0 coordinates and is the only database writer; ranks
// 1..P-1 ask for jobs (largest estimated cost first), run them in-process and stream their
// protocol lines (sched/worker.h) to rank 0. SIGTERM (mpirun forwards it to every rank, as
// Slurm's time limit does) makes every worker checkpoint its job and report; rank 0 marks the jobs
// interrupted and every rank exits 0; the next launch resumes them. Returns the exit code.
int run_study_mpi(const study::Study& study, const RunOptions& options);

}  // namespace sched
