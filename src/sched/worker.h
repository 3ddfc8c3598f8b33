#pragma once

#include <string>

#include "study/study_spec.h"

namespace sched {

// A study job run in a child process. The child writes its results into the job's folder
// (samples.csv, snapshots, pictures) and streams them to the coordinator as lines on `fd`:
//   S <t> <index> <region> <value>      one sample
//   P <time> <end_time> <particle_steps_per_second>
//   D <particles> <steps> <time_step> <wall_seconds>    done
//   E <message>                          failed (then exit status 3)
// A SIGTERM stops the job between chunks of steps (exit status 4, no D line).
[[noreturn]] void run_worker(const study::StudyJob& job, const std::string& folder, int fd);

}  // namespace sched
