// The fill measure (job/fill_measure.h) on beds built by hand, whose solid fraction and surface
// are known: beads on a simple cubic lattice of spacing a = 1.1 d in the study's ordinary drum,
// whose solid fraction is (pi / 6) d^3 / a^3 = 0.3934. The grid of points a third of a diameter
// apart samples it to within about 0.006: the interior's top cuts the lattice's top layer at a
// phase that depends on the region (0.388 to 0.400 for the cuts of these tests), hence the
// tolerance of 0.012. Counting the empty band above the low side of the stepped bed, as the
// measure once did, reads 0.340.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "job/fill_measure.h"
#include "job_test_support.h"

namespace {

using jobtest::json;
using jobtest::Vec3;

constexpr double kDiameter = 0.01;
constexpr double kSpacing = 1.1 * kDiameter;
const double kLatticeSolid = std::numbers::pi / 6.0 * std::pow(kDiameter / kSpacing, 3);
constexpr double kSamplingTolerance = 0.012;

study::DrumJob ordinary_mono_job() {
  return jobtest::resolve({{"kind", "drum"},
                           {"drum", "ordinary"},
                           {"bed", {{"dispersity", "mono"}, {"fill_fraction", 0.7}}},
                           {"rotation", {{"rpm", 8}, {"duration", 0.5}}}});
}

// Lattice beads inside the drum whose centres lie at or below top(x).
dem::Particles lattice_bed(const study::DrumJob& job, const std::function<double(double)>& top) {
  const double R = job.drum.radius();
  const double W = job.drum.width;
  const double r = 0.5 * kDiameter;
  dem::Particles beads;
  std::uint32_t id = 0;
  for (double x = -R + r; x <= R - r; x += kSpacing) {
    for (double z = -R + r; z <= top(x); z += kSpacing) {
      if (std::hypot(x, z) > R - r) continue;
      for (double y = r; y <= W - r; y += kSpacing) {
        beads.id.push_back(id++);
        beads.position.push_back(Vec3(x, y, z));
        beads.radius.push_back(r);
      }
    }
  }
  return beads;
}

TEST(FillMeasure, AFlatLatticeBedHasTheLatticesSolidFractionAndItsSurface) {
  const auto job = ordinary_mono_job();
  const double top_centre = 0.03;
  const auto bed = lattice_bed(job, [&](double) { return top_centre; });
  const auto fill = job::measure_fill(job, bed, {});
  ASSERT_TRUE(fill.has_value());
  EXPECT_NEAR(fill->interior_solid_fraction, kLatticeSolid, kSamplingTolerance);
  // The lattice's top layer of centres lies at most one spacing below top_centre; a bed of the
  // lattice's density with a sharp top would end half a spacing above that layer.
  const double R = job.drum.radius();
  const double layer =
      -R + 0.5 * kDiameter + std::floor((top_centre + R - 0.5 * kDiameter) / kSpacing) * kSpacing;
  EXPECT_NEAR(fill->surface_height, layer + 0.5 * kSpacing, 0.3 * kSpacing);
}

// A surface that steps down by six diameters on the right: the bed's median top is the high
// side's (it covers more of the chord), and the interior on the low side must still stop below
// its own surface, not count the empty band above it.
TEST(FillMeasure, AStepInTheSurfaceDoesNotCountTheSpaceAboveTheLowSide) {
  const auto job = ordinary_mono_job();
  const auto bed = lattice_bed(job, [](double x) { return x < 0.05 ? 0.03 : -0.03; });
  const auto fill = job::measure_fill(job, bed, {});
  ASSERT_TRUE(fill.has_value());
  EXPECT_NEAR(fill->interior_solid_fraction, kLatticeSolid, kSamplingTolerance);
}

}  // namespace
