#pragma once

namespace sched {

// The cores this process may run on: its CPU affinity (what Slurm's --cpus-per-task, taskset or
// mpirun's binding leave it), not the machine's core count, so that a job step given 8 cores of
// a 64-core node starts 8 workers, not 64. At least 1.
int usable_cores();

}  // namespace sched
