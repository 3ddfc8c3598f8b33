#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "dem/particles.h"
#include "dem/scene.h"
#include "study/drum_job.h"

namespace job {

// Puts a drum job's bed into the drum during the fill, in insertion waves that run_drum_job hands
// to the engine at the filler's own times. Two ways (protocol.fill): PouredFiller (the default:
// beads rain from inlets at the top, as the reference study filled its drum) and LatticeFiller
// (a jittered FCC lattice per wave, denser). Both are reproducible from the job's seed: each wave
// draws from its own generator seeded from the seed and the wave's number, so a resumed job that
// restores placed() and waves() inserts the same beads as one that ran straight through.
class BedFiller {
 public:
  BedFiller(const study::DrumJob& job, std::vector<dem::Wall> walls)
      : job_(&job), walls_(std::move(walls)) {}
  virtual ~BedFiller() = default;

  // When the waves come, as fractions of protocol.fill_time, rising, the first at 0. A bed not
  // complete after the last wave is an error.
  virtual const std::vector<double>& wave_fractions() const = 0;

  // The next wave's beads, species 0 then 1; `existing` are the beads already in (none for the
  // first wave). Empty when the bed is complete or nothing fits yet.
  virtual std::vector<dem::ParticleInit> next_wave(const dem::Particles* existing) = 0;

  bool complete() const {
    return placed_[0] == job_->bed.counts[0] && placed_[1] == job_->bed.counts[1];
  }
  const std::array<std::size_t, 2>& placed() const { return placed_; }
  int waves() const { return wave_; }
  // Continues a filler that had placed `placed` beads in `waves` waves (a resumed job).
  void restore(const std::array<std::size_t, 2>& placed, int waves) {
    placed_ = placed;
    wave_ = waves;
  }

 protected:
  const study::DrumJob* job_;
  std::vector<dem::Wall> walls_;  // the drum's walls, internals and splitter, at rest
  std::array<std::size_t, 2> placed_{0, 0};
  int wave_ = 0;
};

// The filler that job.protocol.fill asks for, over the scene's walls.
std::unique_ptr<BedFiller> make_bed_filler(const study::DrumJob& job,
                                           const std::vector<dem::Wall>& walls);

// Thickness of the filling's splitter plate [m]: thin against a bead, thick against a step.
inline constexpr double kSplitterThickness = 0.002;

}  // namespace job
