#pragma once

#include <functional>

namespace job {

struct JobResumeState;

// How a job runs: its engine threads, and for a drum job its checkpoints and where it resumes.
// Every caller (drumix simulate, the study workers) sets the thread count here and nowhere else.
struct RunControl {
  // Simulated seconds (since the start of filling) between checkpoints; 0: none. Checkpoints are
  // pinned to steps (multiples of round(every / dt)), so they do not change the run. Drum jobs
  // only.
  double checkpoint_every = 0.0;
  // Continue from this state instead of starting afresh. Drum jobs only.
  const JobResumeState* resume = nullptr;
  // Threads of the engine (>= 1). The results do not depend on it (dem::Engine::set_threads),
  // so a job checkpointed on one count may resume on another.
  int threads = 1;
  // Polled between chunks of steps: the thread count from then on (>= 1), e.g. the cores a study
  // coordinator frees as its queue drains. Empty: `threads` throughout.
  std::function<int()> threads_now;
};

}  // namespace job
