#pragma once

#include "job/bed_filler.h"

namespace job {

// protocol.fill "lattice": each wave fills the free part of each species' side (above every bead
// already there) with a jittered FCC lattice, bottom up; the beads fall under gravity and the next
// wave, a moment later, goes above them. A drum wide enough for its bed takes it in one wave; a
// narrow one (few beads across its width) needs two or three. Every bead keeps a clearance of 2 %
// of its radius from walls and the lattice keeps them 5 % apart, so no bead overlaps anything.
// The settled bed is denser than a poured one (solid fraction ~0.64 against ~0.59).
class LatticeFiller final : public BedFiller {
 public:
  using BedFiller::BedFiller;
  const std::vector<double>& wave_fractions() const override;
  std::vector<dem::ParticleInit> next_wave(const dem::Particles* existing) override;
};

}  // namespace job
