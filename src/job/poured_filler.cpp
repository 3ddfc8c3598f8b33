#include "job/poured_filler.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/random.h"
#include "dem/drum.h"
#include "job/bed_occupancy.h"

namespace job {

namespace {

using drumix::Vec3;

constexpr double kWallClearance = 0.02;  // of the bead's radius, to walls and other beads
// Top-ups at the pour's rate, up to 0.88 of the fill time. A crowded batch stops at its first
// bead that finds no room in kAttemptsPerBead tries, so near the end of a nearly full drum each
// batch places only part of what is due, and the number of top-ups a bed needs varies from seed
// to seed: the 75 % fill of configuration C (its paddles keep the bed looser, so it reaches
// higher) needed six of them with 4 of 5 seeds tried. The last top-up
// leaves 0.12 of the fill time for its beads to fall the few centimetres from the inlet onto the
// heap before the splitter is lifted; a bed that is complete earlier never sees the later ones.
constexpr int kTopUpBatches = 10;
constexpr int kAttemptsPerBead = 400;
constexpr double kDownwardSpeed = 0.3;  // [m/s], as the LIGGGHTS anchor deck's insertion
constexpr double kSpeedJitter = 0.05;   // [m/s] per component

}  // namespace

double flat_surface_height(double radius, double fill_fraction) {
  // The segment below a chord at central angle theta holds (theta - sin theta) / (2 pi) of the
  // disk; it grows with theta, so bisection finds the angle for the fraction.
  const double target = 2.0 * std::numbers::pi * std::clamp(fill_fraction, 0.0, 1.0);
  double lo = 0.0;
  double hi = 2.0 * std::numbers::pi;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mid - std::sin(mid) < target ? lo : hi) = mid;
  }
  return -radius * std::cos(0.25 * (lo + hi));
}

PouredFiller::PouredFiller(const study::DrumJob& job, std::vector<dem::Wall> walls)
    : BedFiller(job, std::move(walls)) {
  for (const auto& wall : walls_) {
    if (wall.name != "drum" && wall.name != "splitter") internals_.push_back(wall);
  }
  for (int k = 0; k < kPourBatches + kTopUpBatches; ++k) {
    fractions_.push_back(kPourShare * k / kPourBatches);
  }
  const double R = job.drum.radius();
  const double large = std::max(job.bed.diameters[0], job.bed.diameters[1]);
  // Two large diameters above the bed's final surface leaves room for the heap a batch makes
  // before it spreads; three diameters of inlet at least, below the drum's top.
  const double surface = flat_surface_height(R, job.bed.fill_fraction);
  inlet_floor_ = std::min(surface + 2.0 * large, R - 3.0 * large);
}

bool PouredFiller::shadowed(const Vec3& x, double radius) const {
  // Spheres of half the step along the way up touch whatever the line passes, however thin.
  for (double z = x.z(); z < inlet_floor_; z += radius) {
    if (!dem::clear_of_walls(internals_, Vec3(x.x(), x.y(), z), 0.5 * radius, 0.0)) return true;
  }
  return false;
}

std::vector<dem::ParticleInit> PouredFiller::next_wave(const dem::Particles* existing) {
  const double R = job_->drum.radius();
  const double W = job_->drum.width;
  const bool vertical = job_->protocol.splitter == study::Splitter::kSideBySide;
  const bool axial = job_->protocol.splitter == study::Splitter::kAxial;
  const bool stacked = !vertical && !axial;
  const int batch = wave_;
  // Each batch has its own generator, so a batch does not depend on how many draws came before.
  drumix::Random random(job_->seed * 1000003ULL + static_cast<std::uint64_t>(batch));
  ++wave_;

  const double large = std::max(job_->bed.diameters[0], job_->bed.diameters[1]);
  BedOccupancy occupied(2.0 * large);
  if (existing) {
    // Only beads that can reach the inlets matter. With internals the inlets reach down into the
    // bed (the space the internals shadow, below), so every bead does: a new bead placed without
    // checking the beads already in a pocket between paddles overlaps them, and the pocket's walls
    // hold that overlap as locked-in compression through settling.
    const double below =
        internals_.empty() ? inlet_floor_ - 2.0 * large : -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < existing->size(); ++i) {
      if (existing->position[i].z() >= below) {
        occupied.add(existing->position[i], existing->radius[i]);
      }
    }
  }

  std::vector<dem::ParticleInit> wave;
  for (std::uint8_t s = 0; s < 2; ++s) {
    // The batches this species pours in; how many of its beads should be in after this one.
    const int first = stacked && s == 1 ? kPourBatches / 2 : 0;
    const int last = stacked && s == 0 ? kPourBatches / 2 : kPourBatches;
    if (batch < first) continue;
    const std::size_t count = job_->bed.counts[s];
    const int done = std::min(batch + 1, last) - first;
    const auto due = static_cast<std::size_t>(
        std::ceil(static_cast<double>(count) * done / static_cast<double>(last - first)));
    if (due <= placed_[s]) continue;
    std::size_t wanted = std::min(due, count) - placed_[s];

    const double r = 0.5 * job_->bed.diameters[s];
    const double margin = (1.0 + kWallClearance) * r;
    const double splitter_gap = 0.5 * kSplitterThickness + margin;
    const double side = s == 0 ? -1.0 : 1.0;
    // With internals the space they shadow from the inlets is an inlet too (below).
    Vec3 lower(-R + margin, margin, internals_.empty() ? inlet_floor_ : -R + margin);
    Vec3 upper(R - margin, W - margin, R - margin);
    if (vertical) {
      (s == 0 ? upper : lower).x() = side * splitter_gap;
    } else if (axial) {
      (s == 0 ? upper : lower).y() = 0.5 * W + side * splitter_gap;
    }
    const auto fits = [&](const Vec3& x) {
      if (std::hypot(x.x(), x.z()) > R - margin) return false;
      if (x.z() < inlet_floor_ && !shadowed(x, r)) return false;
      if (!occupied.clear(x, r, kWallClearance * r)) return false;
      return dem::clear_of_walls(walls_, x, r, kWallClearance * r);
    };
    while (wanted > 0) {
      bool placed = false;
      for (int attempt = 0; attempt < kAttemptsPerBead && !placed; ++attempt) {
        const Vec3 x(random.uniform(lower.x(), upper.x()), random.uniform(lower.y(), upper.y()),
                     random.uniform(lower.z(), upper.z()));
        if (!fits(x)) continue;
        dem::ParticleInit bead;
        bead.position = x;
        bead.velocity = Vec3(random.uniform(-kSpeedJitter, kSpeedJitter),
                             random.uniform(-kSpeedJitter, kSpeedJitter),
                             -kDownwardSpeed + random.uniform(-kSpeedJitter, kSpeedJitter));
        bead.radius = r;
        bead.species = s;
        occupied.add(x, r);
        wave.push_back(bead);
        placed = true;
      }
      // The inlet is crowded: the rest waits for the next batch.
      if (!placed) break;
      ++placed_[s];
      --wanted;
    }
  }
  return wave;
}

}  // namespace job
