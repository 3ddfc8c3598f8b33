#pragma once

#include "job/bed_filler.h"

namespace job {

// protocol.fill "poured" (the default), the way the reference study filled its drum: "two groups
// of particles from separate inlets placed on the top of the mixer, separated by a cross-sectional
// splitter". Each species has an inlet: the part of the drum above the bed-to-be (from two large
// diameters over the flat surface that the fill fraction gives, up to the drum's top) on its side
// of the splitter — x < 0 or x > 0 side by side, y below or above mid-width with the axial
// splitter; without a splitter both share the whole inlet, species 0 pouring over the first half
// of the time and species 1 over the second. Beads appear there at random positions clear of
// every bead and wall (2 % of their radius), with a small random velocity (0.3 m/s downwards,
// each component ±0.05 m/s), in kPourBatches equal batches over the first kPourShare of the fill
// time — a steady rate — and fall under gravity; the rest of the fill time lets the last of them
// land before the splitter is lifted. A batch that cannot place all its beads (its inlet still
// crowded by the last one's) carries the rest over to the next, and up to ten top-up batches
// follow the last, at the same rate; a bed still incomplete after them is an error, never a
// silently smaller bed. The random sequential placement at a few per cent solid fraction never
// saturates the way a one-shot insertion does, so every batch normally goes in whole, until the
// last few batches of a nearly full drum.
//
// In a drum with internals, the space of each side that an internal shadows from the inlets (the
// way straight up from it to the inlets' floor crosses a paddle or the shaft) is an inlet as well:
// beads poured onto a near-horizontal paddle would otherwise close off the space beneath it, which
// the beads of a real pour reach through the gaps between paddle tips and wall, and the bed of a
// 70 % fill could not be placed (the half-size drum's paddle tips leave less than two 8 mm beads
// of gap). Beads appear there at the same steady rate, so the settled bed has no large voids.
class PouredFiller final : public BedFiller {
 public:
  PouredFiller(const study::DrumJob& job, std::vector<dem::Wall> walls);
  const std::vector<double>& wave_fractions() const override { return fractions_; }
  std::vector<dem::ParticleInit> next_wave(const dem::Particles* existing) override;

  static constexpr int kPourBatches = 35;
  static constexpr double kPourShare = 0.7;

 private:
  // True when the way straight up from `x` to the inlets' floor is blocked by an internal.
  bool shadowed(const drumix::Vec3& x, double radius) const;

  std::vector<dem::Wall> internals_;  // shaft, paddles, STL internals
  std::vector<double> fractions_;
  double inlet_floor_ = 0.0;
};

// The height [m] of the flat surface of a bed filling `fill_fraction` of a drum's circular
// cross-section (axis at z = 0, radius `radius`): the chord that cuts off that share of the disk.
double flat_surface_height(double radius, double fill_fraction);

}  // namespace job
