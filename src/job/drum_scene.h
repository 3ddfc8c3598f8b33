#pragma once

#include <array>
#include <vector>

#include "dem/drum.h"
#include "dem/engine.h"
#include "dem/scene.h"
#include "study/drum_job.h"

namespace job {

// The drum of a job as the engine sees it: its radius, width, internals and spin (rotation from
// the end of settling, with the job's ramp).
dem::DrumShape drum_shape(const study::DrumJob& job);

// Inserts a drum job's bed in waves: each wave fills the free part of each species' side (above
// every bead already there) with a jittered FCC lattice, bottom up; the beads fall under gravity
// and the next wave, a moment later, goes above them. A drum wide enough for its bed takes it in
// one wave; a narrow one (few beads across its width) needs two or three. Waves are reproducible:
// each draws from its own generator seeded from the job's seed and the wave's number.
class DrumFiller {
 public:
  DrumFiller(const study::DrumJob& job, std::vector<dem::Wall> walls);

  // The next wave's beads, species 0 then 1; `existing` are the beads already in (none for the
  // first wave). Empty when the bed is complete or nothing fits yet.
  std::vector<dem::ParticleInit> next_wave(const dem::Particles* existing);

  bool complete() const;
  const std::array<std::size_t, 2>& placed() const { return placed_; }
  int waves() const { return wave_; }
  // Continues a filler that had placed `placed` beads in `waves` waves (a resumed job).
  void restore(const std::array<std::size_t, 2>& placed, int waves) {
    placed_ = placed;
    wave_ = waves;
  }

 private:
  const study::DrumJob* job_;
  std::vector<dem::Wall> walls_;
  std::array<std::size_t, 2> placed_{0, 0};
  int wave_ = 0;
};

// The engine's scene of a drum job at the start of filling, with the first wave of its bed: glass
// beads on a jittered FCC lattice at rest, species 0 on the −x side of the splitter (or below y =
// width/2 for the axial one, or at the bottom without splitter), species 1 on the other; the drum
// with its internals (paddles or STL files) and the splitter, removed at the end of the fill. Every
// bead keeps a clearance of 2 % of its radius from walls and the lattice keeps them 5 % apart, so
// no bead overlaps anything. Later waves come from DrumFiller (run_drum_job inserts them).
dem::Scene build_drum_scene(const study::DrumJob& job);

// The scene and the filler that inserts the later waves.
struct DrumSetup {
  dem::Scene scene;
  DrumFiller filler;
};
DrumSetup prepare_drum(const study::DrumJob& job);

// Insertion waves come at these fractions of the fill time; a bed not complete after the last is
// an error (the drum is too narrow for its beads in that time).
inline constexpr double kWaveFractions[] = {0.0,    0.0625, 0.125,  0.1875, 0.25,   0.3125,
                                           0.375,  0.4375, 0.5,    0.5625, 0.625,  0.6875};

}  // namespace job
