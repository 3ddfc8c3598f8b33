#pragma once

#include <optional>
#include <string>
#include <vector>

namespace study {

// How long jobs take, from what this machine measured. The results databases record every
// finished job's particle-steps per second of wall time; a planned job is estimated from the
// finished jobs like it (the same drum and dispersity, a bead count within a factor of 1.5),
// else from the benchmark figure kEstimatedParticleStepsPerSecond. A rate recorded on a loaded
// machine, another CPU or a cluster node is that machine's, which the benchmark figure is not.

// A finished job's measured rate, and what makes another job like it.
struct RecordedRate {
  std::string kind;  // drum_kind() of its spec
  double beads = 0.0;
  double particle_steps_per_second = 0.0;  // per second of its wall time
};

// "280 mm, 8 paddles, bi": what, beside the bead count, sets a job's speed.
std::string drum_kind(double diameter, std::size_t paddles, bool bidisperse);

// The rates of the recorded jobs like one of `beads` beads and `kind`: how many, their median,
// lowest and highest. Empty when none is like it.
struct RateEstimate {
  std::size_t jobs = 0;
  double median = 0.0;
  double low = 0.0;
  double high = 0.0;
};
std::optional<RateEstimate> similar_rate(const std::vector<RecordedRate>& recorded,
                                         const std::string& kind, double beads);

}  // namespace study
