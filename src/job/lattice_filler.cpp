#include "job/lattice_filler.h"

#include <algorithm>
#include <cmath>

#include "core/random.h"
#include "dem/drum.h"
#include "dem/insertion.h"
#include "job/bed_occupancy.h"

namespace job {

namespace {

using drumix::Vec3;

// Spacing of the fill lattice over touching (1.05: packing 0.64, beads 5 % of a diameter apart)
// and the clearance to walls, as fractions of the bead's radius.
constexpr double kLatticeSpacing = 1.05;
constexpr double kWallClearance = 0.02;

}  // namespace

const std::vector<double>& LatticeFiller::wave_fractions() const {
  // Waves every 1/16 of the fill time over its first 70 %: the last has time to land before the
  // splitter is lifted.
  static const std::vector<double> fractions{0.0,   0.0625, 0.125, 0.1875, 0.25,  0.3125,
                                             0.375, 0.4375, 0.5,   0.5625, 0.625, 0.6875};
  return fractions;
}

std::vector<dem::ParticleInit> LatticeFiller::next_wave(const dem::Particles* existing) {
  const double R = job_->drum.radius();
  const double W = job_->drum.width;
  const bool vertical = job_->protocol.splitter == study::Splitter::kSideBySide;
  const bool axial = job_->protocol.splitter == study::Splitter::kAxial;
  const bool stacked = !vertical && !axial;
  // Each wave has its own generator, so a wave does not depend on how many draws came before.
  drumix::Random random(job_->seed * 1000003ULL + static_cast<std::uint64_t>(wave_));
  ++wave_;
  std::vector<dem::ParticleInit> wave;
  for (std::uint8_t s = 0; s < 2; ++s) {
    const std::size_t wanted = job_->bed.counts[s] - placed_[s];
    if (wanted == 0) continue;
    // Without a splitter species 1 goes on top of species 0, once all of it is in.
    if (stacked && s == 1 && placed_[0] < job_->bed.counts[0]) break;
    const double side = s == 0 ? -1.0 : 1.0;
    const auto on_side = [&](const Vec3& x) {
      if (vertical) return side * x.x() >= 0.0;
      if (axial) return side * (x.y() - 0.5 * W) >= 0.0;
      return true;
    };
    const double r = 0.5 * job_->bed.diameters[s];
    const double margin = (1.0 + kWallClearance) * r;
    // Beads already in (earlier waves, and species 0 of this one) are kept clear of by the same
    // gap as the lattice keeps between its own sites.
    BedOccupancy occupied(2.0 * std::max(job_->bed.diameters[0], job_->bed.diameters[1]));
    if (existing) {
      for (std::size_t i = 0; i < existing->size(); ++i) {
        occupied.add(existing->position[i], existing->radius[i]);
      }
    }
    for (const auto& b : wave) occupied.add(b.position, b.radius);
    // Without a splitter, species 1 lies on top of species 0: above its highest bead.
    double floor_z = -R;
    if (stacked && s == 1) {
      if (existing) {
        for (std::size_t i = 0; i < existing->size(); ++i) {
          floor_z = std::max(floor_z, existing->position[i].z() + existing->radius[i] + margin);
        }
      }
      for (const auto& b : wave) floor_z = std::max(floor_z, b.position.z() + b.radius + margin);
    }
    const auto inside = [&](const Vec3& x) {
      if (std::hypot(x.x(), x.z()) > R - margin) return false;
      if (x.y() < margin || x.y() > W - margin) return false;
      if (!on_side(x) || x.z() < floor_z) return false;
      if (!occupied.clear(x, r, (kLatticeSpacing - 1.0) * r)) return false;
      return dem::clear_of_walls(walls_, x, r, kWallClearance * r);
    };
    // Each wave shifts its lattice by a different fraction of the site spacing, so the gaps the
    // fallen beads leave (against curved walls and paddles) are tried at new positions.
    const int index = wave_ - 1;
    const double pitch = kLatticeSpacing * 2.0 * r;
    const Vec3 shift =
        pitch * Vec3(0.25 * (index % 4), 0.5 * ((index / 2) % 2), 0.25 * ((index + 2) % 4));
    const auto beads = dem::lattice_fill_up_to(wanted, r, s, Vec3(-R, 0.0, -R) - shift,
                                               Vec3(R, W, R), inside, random, kLatticeSpacing);
    placed_[s] += beads.size();
    wave.insert(wave.end(), beads.begin(), beads.end());
  }
  return wave;
}

}  // namespace job
