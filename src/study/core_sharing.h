#pragma once

#include <cstddef>
#include <vector>

namespace study {

// How a study's cores go to its jobs: one policy, used by every launcher of `drumix run` (worker
// processes, MPI ranks, srun steps) and by `drumix plan --cores`, so that the plan projects the
// run it describes. Pure functions of counts, tested on their own (tests/study).

// The engine threads of a job that starts now in a pool of cores: the pool's free cores split
// among the jobs that can start with it (`starting`: those waiting, up to the pool's free job
// slots), at least one; a remainder goes to the first of them, the largest, since the queue is
// ordered by cost.
int threads_for_starting_job(int free_cores, std::size_t starting);

// A running job as the sharing sees it.
struct RunningJob {
  double work_left = 0.0;  // core-hours still to run (estimated cost times the share left)
  int threads = 1;         // what it runs on now
};

// Once no job waits, the pool's `cores` go to its running jobs: an equal share each, and one more
// each to those with the most work left until the cores are used up; of jobs with as much left,
// those on more threads already keep them, so that nothing changes for nothing. Returns the new
// thread count of each job, in the order given. With as many jobs as cores or more, every job
// keeps what it has: there is nothing to share.
std::vector<int> shared_threads(int cores, const std::vector<RunningJob>& running);

}  // namespace study
