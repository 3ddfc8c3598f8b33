#pragma once

#include <functional>
#include <string>

#include "study/study_spec.h"

namespace sched {

// A study job run in a child process. The child writes its results into the job's folder
// (samples.csv, snapshots, pictures) and streams them to the coordinator as lines on `fd`:
//   S <t> <index> <region> <value>      one sample
//   T <t>                                the samples of time t are complete
//   P <time> <end_time> <particle_steps_per_second>
//   D <particles> <steps> <time_step> <wall_seconds>    done
//   E <message>                          failed (then exit status 3)
//   R <t>                                resumed from a checkpoint: samples from t on are new
//   W <text>                             a remark for the job's log (a checkpoint passed over)
//   C <seconds>                          a checkpoint was written, taking that long
// The job continues from its newest valid checkpoint.h5 (or checkpoint.prev.h5) in `folder` and
// writes one every `checkpoint_every` simulated seconds (0: never) and when stopped. A SIGTERM
// stops the job between chunks of steps after a checkpoint (exit status 4, no D line).
[[noreturn]] void run_worker(const study::StudyJob& job, const std::string& folder, int fd,
                             double checkpoint_every);

// The same, in this process (an MPI rank): returns the exit status instead of exiting; `write`
// receives each protocol line; `stop` is polled between chunks of steps.
int run_job_streaming(const study::StudyJob& job, const std::string& folder,
                      double checkpoint_every, const std::function<void(const std::string&)>& write,
                      const std::function<bool()>& stop);

}  // namespace sched
