#pragma once

#include <vector>

namespace study {

// How fast one job runs on T threads: T x per-core rate x efficiency(T), with
// efficiency(T) = 1 / (1 + s (T - 1)) and s = 1 / e2 - 1 from the efficiency e2 measured on two
// threads (bench/thread_scaling.sh): each extra thread adds the same share of overhead (the
// serial neighbour builds, the barrier, the crossing contacts). Beyond two threads this is a
// model, not a measurement.
struct ThreadModel {
  double two_thread_efficiency = 1.0;
  double efficiency(int threads) const;
};

// The two-thread efficiency that plans assume: bench/thread_scaling.sh on the study's largest
// bed (full-size drum, configuration C, bi-disperse), 2-core AMD EPYC VM, 2026-12-24: 0.88 and
// 0.86 in two runs, the lower kept (docs/benchmarks.md).
inline constexpr double kMeasuredTwoThreadEfficiency = 0.86;

// How a job's threads pay off with its size. The cost the threads share each step (their
// barriers and hand-offs, the serial part of a neighbour build) weighs more in a small bed, so the
// overhead s of ThreadModel grows as the bed shrinks: s(N) = a + b / N for N beads, through two
// measured two-thread speed-ups on the 2-core AMD EPYC VM (2026-12-24): 0.94 on the demo job
// (jobs/demo-job.json, 1 400 beads: s = 1.128) and 1.75 on the study's full-size configuration
// C bi-disperse bed (29 000 beads: s = 0.143). Nothing beyond those two sizes is measured.
ThreadModel thread_model_for_beads(double beads);

// The threads a job of `beads` beads gets when none are asked for (drumix simulate): the most,
// up to `hardware_threads`, such that each thread added still speeds the job up by 10 % or more
// under thread_model_for_beads. One for the demo's 1 400 beads, two for the study's beds on two
// cores.
int default_thread_count(double beads, int hardware_threads);

struct Makespan {
  double hours = 0.0;           // until the last job ends
  int largest_job_threads = 1;  // the most threads the most costly job ran on
};

// The wall time of a study's jobs (their costs in core-hours at one thread) on `nodes` nodes of
// `cores` cores, as `drumix run` hands out cores: jobs start largest first, each on the node with
// the most free cores, with threads = the free cores of that node split among the jobs that can
// start with it (at least one each); once no job waits, each node's cores are shared among the
// jobs it still runs (an equal share, one more for those with the most work left), so the jobs
// of a study's tail grow as others end.
Makespan projected_makespan(std::vector<double> job_core_hours, int cores, int nodes,
                            const ThreadModel& model);

}  // namespace study
