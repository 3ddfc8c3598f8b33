#include "mixing/bed_surface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/error.h"
#include "mixing/region.h"
#include "test_beds.h"

namespace mixing {
namespace {

using drumix::Vec3;

constexpr double kDrumRadius = 0.14;
constexpr double kDrumWidth = 0.035;
constexpr double kBeadRadius = 0.005;

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

// 5 mm beads filling the part of the drum below the plane z = height + tan(theta) x, as a random
// packing: random sequential addition of non-overlapping beads, each wholly inside the drum and
// below the plane. A lattice would not do: its rows, a little tilted against the plane, make
// terraces as long as the chord, and the fit would measure the lattice instead of the plane.
ParticleBed inclined_bed(double theta_deg, double height, std::uint64_t seed) {
  const double slope = std::tan(radians(theta_deg));
  const double d = 2.0 * kBeadRadius;
  // Cells one diameter wide: overlapping beads lie in the same or a neighbouring cell.
  const int nx = static_cast<int>(2.0 * kDrumRadius / d) + 1;
  const int ny = static_cast<int>(kDrumWidth / d) + 1;
  std::vector<std::vector<Vec3>> cells(static_cast<std::size_t>(nx * ny * nx));
  auto cell_of = [&](double v, double lo, int n) {
    return std::clamp(static_cast<int>((v - lo) / d), 0, n - 1);
  };
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> across(-kDrumRadius, kDrumRadius);
  std::uniform_real_distribution<double> along(kBeadRadius, kDrumWidth - kBeadRadius);
  ParticleBed bed;
  for (int attempt = 0; attempt < 100000; ++attempt) {
    const Vec3 p(across(rng), along(rng), across(rng));
    if (std::hypot(p.x(), p.z()) + kBeadRadius > kDrumRadius) continue;
    // The whole bead below the plane: its signed distance from it is at most -radius.
    if ((p.z() - height - slope * p.x()) / std::sqrt(1.0 + slope * slope) > -kBeadRadius) {
      continue;
    }
    const int cx = cell_of(p.x(), -kDrumRadius, nx);
    const int cy = cell_of(p.y(), 0.0, ny);
    const int cz = cell_of(p.z(), -kDrumRadius, nx);
    bool free = true;
    for (int i = std::max(cx - 1, 0); free && i <= std::min(cx + 1, nx - 1); ++i) {
      for (int j = std::max(cy - 1, 0); free && j <= std::min(cy + 1, ny - 1); ++j) {
        for (int k = std::max(cz - 1, 0); free && k <= std::min(cz + 1, nx - 1); ++k) {
          for (const auto& q : cells[static_cast<std::size_t>((i * ny + j) * nx + k)]) {
            if ((q - p).squaredNorm() < d * d) free = false;
          }
        }
      }
    }
    if (!free) continue;
    cells[static_cast<std::size_t>((cx * ny + cy) * nx + cz)].push_back(p);
    bed.positions.push_back(p);
    bed.species.push_back(bed.size() % 2 == 0 ? 0 : 1);
    bed.radii.push_back(kBeadRadius);
  }
  return bed;
}

// A centrifuged bed: `layers` rings of touching beads against the wall, across the drum's width.
ParticleBed ring_bed(int layers) {
  ParticleBed bed;
  for (double y = kBeadRadius; y <= kDrumWidth - kBeadRadius + 1e-12; y += 2.0 * kBeadRadius) {
    for (int layer = 0; layer < layers; ++layer) {
      const double rho = kDrumRadius - kBeadRadius - layer * 2.0 * kBeadRadius;
      const int count = static_cast<int>(2.0 * std::numbers::pi * rho / (2.0 * kBeadRadius));
      for (int j = 0; j < count; ++j) {
        const double a = 2.0 * std::numbers::pi * j / count;
        bed.positions.emplace_back(rho * std::cos(a), y, rho * std::sin(a));
        bed.species.push_back(0);
        bed.radii.push_back(kBeadRadius);
      }
    }
  }
  return bed;
}

SurfaceFit fit(const ParticleBed& bed, const SurfaceOptions& options = {}) {
  return fit_free_surface(bed, select_all(bed), kDrumRadius, options);
}

TEST(FreeSurface, RecoversTheAngleOfAnInclinedBedThroughTheAxis) {
  for (double theta : {0.0, 25.0, 40.0}) {
    for (double sign : {1.0, -1.0}) {
      for (std::uint64_t seed : {1u, 2u, 3u}) {
        SCOPED_TRACE(::testing::Message() << "theta " << sign * theta << " seed " << seed);
        const auto result = fit(inclined_bed(sign * theta, 0.0, seed));
        ASSERT_TRUE(result.valid) << result.reason;
        EXPECT_EQ(result.problem, SurfaceProblem::kNone);
        EXPECT_NEAR(result.angle_deg, theta, 1.5);
        if (theta > 0.0) {
          EXPECT_EQ(result.signed_slope > 0.0, sign > 0.0);
        }
        EXPECT_GE(result.surface_points, 5u);
        // The column tops of a random packing lie within about a radius of the plane.
        EXPECT_LT(result.residual_rms, 2.0 * kBeadRadius);
      }
    }
  }
}

TEST(FreeSurface, RecoversTheAngleOfABedFilledAboveTheAxis) {
  // Here the bed is wider than its surface: the tops of the columns beyond the ends of the chord
  // are the wall, which a light trim does not remove and a high fill puts past the default trim.
  struct Case {
    double theta;
    double height;
    double trim;
  };
  for (const auto& c : {Case{20.0, 0.04, 0.15}, Case{-35.0, 0.04, 0.15}, Case{0.0, 0.04, 0.02},
                        Case{-10.0, 0.11, 0.15}, Case{20.0, 0.11, 0.0}, Case{20.0, 0.11, 0.02}}) {
    SCOPED_TRACE(::testing::Message()
                 << "theta " << c.theta << " height " << c.height << " trim " << c.trim);
    const auto result = fit(inclined_bed(c.theta, c.height, 7), {.trim = c.trim});
    ASSERT_TRUE(result.valid) << result.reason;
    EXPECT_NEAR(result.angle_deg, std::abs(c.theta), 1.5);
    EXPECT_NEAR(result.intercept, c.height, 2.0 * kBeadRadius);
  }
}

TEST(FreeSurface, DoesNotDependOnTheBeadsOrder) {
  const auto bed = inclined_bed(30.0, 0.0, 11);
  const auto a = fit(bed);
  const auto b = fit(testing::shuffled(bed, 5));
  ASSERT_TRUE(a.valid);
  EXPECT_EQ(a.angle_deg, b.angle_deg);
  EXPECT_EQ(a.signed_slope, b.signed_slope);
  EXPECT_EQ(a.residual_rms, b.residual_rms);
  EXPECT_EQ(a.surface_points, b.surface_points);
}

TEST(FreeSurface, AMirroredBedHasTheOppositeSlopeAndTheSameAngle) {
  auto bed = inclined_bed(30.0, 0.0, 13);
  const auto a = fit(bed);
  for (auto& p : bed.positions) p.x() = -p.x();
  const auto b = fit(bed);
  ASSERT_TRUE(a.valid);
  ASSERT_TRUE(b.valid);
  EXPECT_NEAR(a.angle_deg, b.angle_deg, 1.5);
  EXPECT_LT(a.signed_slope * b.signed_slope, 0.0);
}

TEST(FreeSurface, IgnoresBeadsInFlightAboveTheSurface) {
  auto bed = inclined_bed(-30.0, 0.0, 17);
  const double slope = std::tan(radians(-30.0));
  for (double x : {-0.06, 0.0, 0.05}) {
    bed.positions.emplace_back(x, 0.5 * kDrumWidth, slope * x + 0.05);
    bed.species.push_back(0);
    bed.radii.push_back(kBeadRadius);
  }
  const auto result = fit(bed);
  ASSERT_TRUE(result.valid) << result.reason;
  EXPECT_NEAR(result.angle_deg, 30.0, 1.5);
}

TEST(FreeSurface, AnEmptyOrNearlyEmptyBedHasNoSurface) {
  const ParticleBed empty;
  const auto none = fit(empty);
  EXPECT_FALSE(none.valid);
  EXPECT_EQ(none.problem, SurfaceProblem::kTooFewBeads);
  EXPECT_FALSE(none.reason.empty());

  ParticleBed few;
  for (int i = 0; i < 5; ++i) {
    few.positions.emplace_back(0.01 * i, 0.01, -0.13);
    few.species.push_back(0);
    few.radii.push_back(kBeadRadius);
  }
  const auto some = fit(few);
  EXPECT_FALSE(some.valid);
  EXPECT_EQ(some.problem, SurfaceProblem::kTooFewBeads);
}

TEST(FreeSurface, AMonolayerOnTheWallIsTooThin) {
  // One layer of beads lining the bottom third of the wall.
  ParticleBed bed;
  const double rho = kDrumRadius - kBeadRadius;
  for (double y = kBeadRadius; y <= kDrumWidth - kBeadRadius + 1e-12; y += 2.0 * kBeadRadius) {
    for (int j = -14; j <= 14; ++j) {
      const double a = -std::numbers::pi / 2.0 + j * 2.0 * kBeadRadius / rho;
      bed.positions.emplace_back(rho * std::cos(a), y, rho * std::sin(a));
      bed.species.push_back(0);
      bed.radii.push_back(kBeadRadius);
    }
  }
  const auto result = fit(bed);
  EXPECT_FALSE(result.valid);
  EXPECT_EQ(result.problem, SurfaceProblem::kTooThin);
}

TEST(FreeSurface, ACentrifugedRingHasNoFreeSurface) {
  for (int layers : {1, 3}) {
    SCOPED_TRACE(layers);
    const auto result = fit(ring_bed(layers));
    EXPECT_FALSE(result.valid);
    EXPECT_EQ(result.problem, SurfaceProblem::kNoFreeSurface);
    EXPECT_NE(result.reason.find("no free surface"), std::string::npos);
  }
}

TEST(FreeSurface, RejectsBadArguments) {
  const auto bed = inclined_bed(25.0, 0.0, 1);
  const auto all = select_all(bed);
  EXPECT_THROW(fit_free_surface(bed, all, 0.0), drumix::Error);
  EXPECT_THROW(fit_free_surface(bed, all, kDrumRadius, {.trim = 0.5}), drumix::Error);
  EXPECT_THROW(fit_free_surface(bed, all, kDrumRadius, {.trim = -0.1}), drumix::Error);
  EXPECT_THROW(fit_free_surface(bed, all, kDrumRadius, {.columns = -1}), drumix::Error);
  EXPECT_THROW(fit_free_surface(bed, all, kDrumRadius, {.slab_half_width = -0.01}), drumix::Error);
  EXPECT_THROW(fit_free_surface(bed, {static_cast<std::uint32_t>(bed.size())}, kDrumRadius),
               drumix::Error);
  auto pointlike = bed;
  pointlike.radii[0] = 0.0;
  EXPECT_THROW(fit_free_surface(pointlike, all, kDrumRadius), drumix::Error);
  auto lost = bed;
  lost.positions[0].x() = std::nan("");
  EXPECT_THROW(fit_free_surface(lost, all, kDrumRadius), drumix::Error);
}

TEST(FreeSurface, HonoursExplicitOptions) {
  const auto bed = inclined_bed(25.0, 0.0, 3);
  const auto result = fit(bed, {.slab_half_width = 0.01, .columns = 20, .trim = 0.2});
  ASSERT_TRUE(result.valid) << result.reason;
  EXPECT_NEAR(result.angle_deg, 25.0, 1.5);
  EXPECT_LE(result.surface_points, 20u);
}

TEST(FlowRegime, NamesEveryRegime) {
  EXPECT_EQ(to_string(FlowRegime::kSlipping), "slipping");
  EXPECT_EQ(to_string(FlowRegime::kSlumping), "slumping");
  EXPECT_EQ(to_string(FlowRegime::kRolling), "rolling");
  EXPECT_EQ(to_string(FlowRegime::kCascading), "cascading");
  EXPECT_EQ(to_string(FlowRegime::kCataracting), "cataracting");
  EXPECT_EQ(to_string(FlowRegime::kCentrifuging), "centrifuging");
}

TEST(FlowRegime, FollowsMellmannsFroudeTable) {
  EXPECT_EQ(regime_from_froude(0.0), FlowRegime::kSlumping);
  EXPECT_EQ(regime_from_froude(1e-5), FlowRegime::kSlumping);
  EXPECT_EQ(regime_from_froude(3e-4), FlowRegime::kSlumping);
  EXPECT_EQ(regime_from_froude(4e-4), FlowRegime::kRolling);
  EXPECT_EQ(regime_from_froude(1e-3), FlowRegime::kRolling);
  EXPECT_EQ(regime_from_froude(5e-3), FlowRegime::kCascading);
  EXPECT_EQ(regime_from_froude(0.05), FlowRegime::kCascading);
  EXPECT_EQ(regime_from_froude(0.1), FlowRegime::kCataracting);
  EXPECT_EQ(regime_from_froude(0.5), FlowRegime::kCataracting);
  EXPECT_EQ(regime_from_froude(1.0), FlowRegime::kCentrifuging);
  EXPECT_EQ(regime_from_froude(3.0), FlowRegime::kCentrifuging);
  EXPECT_THROW(regime_from_froude(-1e-3), drumix::Error);
  EXPECT_THROW(regime_from_froude(std::nan("")), drumix::Error);
}

TEST(FlowRegime, WithoutMeasurementsTheFroudeNumberDecides) {
  const SurfaceFit not_fitted;
  EXPECT_EQ(classify_flow(1e-3, not_fitted, std::nullopt), FlowRegime::kRolling);
  EXPECT_EQ(classify_flow(0.3, not_fitted, std::nullopt), FlowRegime::kCataracting);
  EXPECT_EQ(classify_flow(2.0, not_fitted, std::nullopt), FlowRegime::kCentrifuging);
}

TEST(FlowRegime, ACorotatingRingCentrifugesFromAThirdOfTheCriticalFroudeNumber) {
  SurfaceFit ring;
  ring.problem = SurfaceProblem::kNoFreeSurface;
  for (double froude : {0.3, 0.5, 2.0}) {
    SCOPED_TRACE(froude);
    EXPECT_EQ(classify_flow(froude, ring, 0.95), FlowRegime::kCentrifuging);
  }
  // Far below the critical speed a wall lined with corotating beads is a highly filled bed
  // turning as a solid body (the half-size drum at 70 % and 16 rpm, Fr = 0.02), not a ring.
  for (double froude : {1e-5, 1e-3, 0.01, 0.2}) {
    SCOPED_TRACE(froude);
    EXPECT_NE(classify_flow(froude, ring, 0.95), FlowRegime::kCentrifuging);
  }
  // A bed lining the wall that does not turn with it (a full drum) keeps the predicted regime.
  EXPECT_EQ(classify_flow(0.01, ring, 0.3), FlowRegime::kCascading);
}

TEST(FlowRegime, SolidBodyRotationUnderAFreeSurfaceIsNotCentrifuging) {
  // Between avalanches a slumping bed turns with the wall: all its wall beads corotate.
  SurfaceFit surface;
  surface.valid = true;
  surface.problem = SurfaceProblem::kNone;
  EXPECT_EQ(classify_flow(1e-5, surface, 0.95), FlowRegime::kSlumping);
  EXPECT_EQ(classify_flow(0.01, surface, 0.95), FlowRegime::kCascading);
}

TEST(FlowRegime, AFreeSurfaceAboveTheCriticalSpeedIsCataracting) {
  SurfaceFit surface;
  surface.valid = true;
  surface.problem = SurfaceProblem::kNone;
  EXPECT_EQ(classify_flow(1.5, surface, 0.5), FlowRegime::kCataracting);
  EXPECT_EQ(classify_flow(1.5, surface, std::nullopt), FlowRegime::kCataracting);
}

TEST(FlowRegime, ABedWhoseWallBeadsStandStillIsSlipping) {
  SurfaceFit surface;
  surface.valid = true;
  surface.problem = SurfaceProblem::kNone;
  EXPECT_EQ(classify_flow(1e-3, surface, 0.02), FlowRegime::kSlipping);
  EXPECT_EQ(classify_flow(1e-3, surface, 0.5), FlowRegime::kRolling);
  // At cataracting speeds wall beads are thrown off: a low fraction is no sign of slip.
  EXPECT_EQ(classify_flow(0.3, surface, 0.02), FlowRegime::kCataracting);
}

TEST(FlowRegime, AFlatSurfaceIsRollingAndABentOneCascadingWhereTheFroudeRangesOverlap) {
  // The study's drum at 8 rpm (Fr = 0.01): Mellmann's rolling and cascading ranges overlap there.
  SurfaceFit flat;
  flat.valid = true;
  flat.problem = SurfaceProblem::kNone;
  flat.bead_diameter = 0.01;
  flat.residual_rms = 0.003;  // a straight line fits within a third of a bead
  SurfaceFit bent = flat;
  bent.residual_rms = 0.008;  // an S-shaped surface strays from any line
  for (double froude : {4e-4, 3e-3, 0.01, 0.05}) {
    SCOPED_TRACE(froude);
    EXPECT_EQ(classify_flow(froude, flat, 0.9), FlowRegime::kRolling);
    EXPECT_EQ(classify_flow(froude, bent, 0.9), FlowRegime::kCascading);
  }
  // Half a diameter is still flat.
  flat.residual_rms = kFlatSurfaceDiameters * flat.bead_diameter;
  EXPECT_EQ(classify_flow(0.01, flat, std::nullopt), FlowRegime::kRolling);
  // Outside the overlap the shape does not decide: slumping, cataracting, slipping stay.
  EXPECT_EQ(classify_flow(1e-5, bent, 0.9), FlowRegime::kSlumping);
  EXPECT_EQ(classify_flow(0.3, flat, 0.9), FlowRegime::kCataracting);
  EXPECT_EQ(classify_flow(0.01, flat, 0.02), FlowRegime::kSlipping);
}

TEST(FlowRegime, RejectsAFractionOutsideTheUnitInterval) {
  EXPECT_THROW(classify_flow(0.01, SurfaceFit{}, 1.2), drumix::Error);
  EXPECT_THROW(classify_flow(0.01, SurfaceFit{}, -0.1), drumix::Error);
}

// --- the conventional measures -----------------------------------------------------------------

TEST(ConventionalRepose, RecoversTheAngleOfAnInclinedBed) {
  for (double theta : {0.0, 20.0, 35.0}) {
    for (double sign : {1.0, -1.0}) {
      for (std::uint64_t seed : {1u, 2u}) {
        SCOPED_TRACE(::testing::Message() << "theta " << sign * theta << " seed " << seed);
        const auto bed = inclined_bed(sign * theta, 0.0, seed);
        const auto m = conventional_repose_angle(bed, select_all(bed));
        ASSERT_TRUE(m.valid) << m.reason;
        EXPECT_NEAR(m.angle_deg, theta, 2.0);
        if (theta > 0.0) {
          EXPECT_EQ(m.signed_slope > 0.0, sign > 0.0);
        }
        // Bead-wide bins over 60 % of a ~0.28 m chord: about 17 of them.
        EXPECT_GE(m.bins, 12u);
        EXPECT_LE(m.bins, 20u);
      }
    }
  }
}

TEST(ConventionalRepose, UsesTheHighestCentreOfEachBinOverTheCentralWindow) {
  // Beads on a line z = 0.5 x + 0.01 across x in [-0.1, 0.1], one per 2.5 mm (two per bin),
  // each with a bead 2 cm below it: the highest centres are the line. A bead far above the line
  // outside the central 60 % is not seen; inside it, it is.
  ParticleBed bed;
  for (int i = 0; i <= 80; ++i) {
    const double x = -0.1 + 0.0025 * i;
    for (double dz : {0.0, -0.02}) {
      bed.positions.push_back(Vec3(x, 0.01, 0.5 * x + 0.01 + dz));
      bed.radii.push_back(0.0025);
      bed.species.push_back(0);
    }
  }
  auto m = conventional_repose_angle(bed, select_all(bed));
  ASSERT_TRUE(m.valid) << m.reason;
  EXPECT_NEAR(m.signed_slope, 0.5, 1e-9);
  EXPECT_NEAR(m.intercept, 0.01, 1e-9);
  EXPECT_NEAR(m.angle_deg, std::atan(0.5) * 180.0 / std::numbers::pi, 1e-7);
  // 60 % of 0.2 m in 5 mm bins: 24.
  EXPECT_EQ(m.bins, 24u);
  ParticleBed outlier = bed;
  outlier.positions.push_back(Vec3(-0.095, 0.01, 0.09));
  outlier.radii.push_back(0.0025);
  outlier.species.push_back(0);
  m = conventional_repose_angle(outlier, select_all(outlier));
  EXPECT_NEAR(m.signed_slope, 0.5, 1e-9);
  outlier.positions.back() = Vec3(0.0, 0.01, 0.09);
  m = conventional_repose_angle(outlier, select_all(outlier));
  EXPECT_GT(std::abs(m.signed_slope - 0.5), 1e-3);
  // A narrower window, given bins.
  m = conventional_repose_angle(bed, select_all(bed), {.bin_width = 0.01, .window = 0.5});
  EXPECT_EQ(m.bins, 10u);
  EXPECT_NEAR(m.signed_slope, 0.5, 1e-9);
}

TEST(ConventionalRepose, NeedsThreeBinsAndChecksItsOptions) {
  ParticleBed bed;
  bed.positions = {Vec3(0, 0, 0), Vec3(0.001, 0, 0.01)};
  bed.radii = {0.005, 0.005};
  bed.species = {0, 1};
  EXPECT_FALSE(conventional_repose_angle(bed, select_all(bed)).valid);
  EXPECT_FALSE(conventional_repose_angle(bed, {}).valid);
  EXPECT_THROW(conventional_repose_angle(bed, select_all(bed), {.window = 0.0}), drumix::Error);
  EXPECT_THROW(conventional_repose_angle(bed, select_all(bed), {.window = 1.5}), drumix::Error);
  EXPECT_THROW(conventional_repose_angle(bed, select_all(bed), {.bin_width = -1.0}), drumix::Error);
}

TEST(DrumSpeed, CriticalSpeedOfTheStudysDrum) {
  EXPECT_NEAR(critical_speed_rpm(0.28), 79.94, 0.005);
  EXPECT_THROW(critical_speed_rpm(0.0), drumix::Error);
}

TEST(DrumSpeed, FroudeNumberIsOneAtTheCriticalSpeed) {
  const double omega = critical_speed_rpm(0.28) * 2.0 * std::numbers::pi / 60.0;
  // 42.3 rounds (60 / 2 pi) sqrt(2 g) = 42.298 up, hence the loose tolerance.
  EXPECT_NEAR(froude_number(omega, 0.14), 1.0, 2e-4);
  EXPECT_DOUBLE_EQ(froude_number(-omega, 0.14), froude_number(omega, 0.14));
  EXPECT_DOUBLE_EQ(froude_number(2.0, 0.5, 2.0), 1.0);
  EXPECT_THROW(froude_number(1.0, -0.14), drumix::Error);
  EXPECT_THROW(froude_number(1.0, 0.14, 0.0), drumix::Error);
}

// Velocities of beads turning with a drum at `omega` about +y: v = omega y x r.
std::vector<Vec3> solid_body(const ParticleBed& bed, double omega) {
  std::vector<Vec3> v;
  for (const auto& p : bed.positions) v.push_back(omega * Vec3::UnitY().cross(p));
  return v;
}

TEST(WallCorotation, ARingTurningWithTheWallCorotatesFully) {
  const auto ring = ring_bed(1);
  for (double omega : {2.0, -2.0}) {
    SCOPED_TRACE(omega);
    EXPECT_DOUBLE_EQ(
        wall_corotation_fraction(ring, solid_body(ring, omega), kDrumRadius, 0.01, omega), 1.0);
  }
}

TEST(WallCorotation, PositiveOmegaCarriesTopOfTheWallTowardPlusX) {
  // The frame's sense: at the top of the wall a positive omega moves beads toward +x.
  ParticleBed bed;
  bed.positions = {Vec3(0, 0.01, kDrumRadius - kBeadRadius)};
  bed.species = {0};
  bed.radii = {kBeadRadius};
  const std::vector<Vec3> forward = {Vec3(2.0 * (kDrumRadius - kBeadRadius), 0, 0)};
  EXPECT_DOUBLE_EQ(wall_corotation_fraction(bed, forward, kDrumRadius, 0.01, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(wall_corotation_fraction(bed, forward, kDrumRadius, 0.01, -2.0), 0.0);
}

TEST(WallCorotation, BeadsAtRestDoNotCorotate) {
  const auto ring = ring_bed(2);
  const std::vector<Vec3> rest(ring.size(), Vec3::Zero());
  EXPECT_DOUBLE_EQ(wall_corotation_fraction(ring, rest, kDrumRadius, 0.02, 2.0), 0.0);
}

TEST(WallCorotation, CountsOnlyBeadsNearTheWall) {
  // Three rings: the outer one turns with the wall, the inner ones rest and are deeper than 1 cm.
  const auto ring = ring_bed(3);
  auto v = solid_body(ring, 2.0);
  for (std::size_t i = 0; i < ring.size(); ++i) {
    if (kDrumRadius - std::hypot(ring.positions[i].x(), ring.positions[i].z()) > 0.01) {
      v[i] = Vec3::Zero();
    }
  }
  EXPECT_DOUBLE_EQ(wall_corotation_fraction(ring, v, kDrumRadius, 0.01, 2.0), 1.0);
  EXPECT_LT(wall_corotation_fraction(ring, v, kDrumRadius, 0.03, 2.0), 0.5);
  // Within 10 %: a bead lagging the wall by 5 % still turns with it, one lagging 20 % does not.
  EXPECT_DOUBLE_EQ(wall_corotation_fraction(ring, solid_body(ring, 1.9), kDrumRadius, 0.01, 2.0),
                   1.0);
  EXPECT_DOUBLE_EQ(wall_corotation_fraction(ring, solid_body(ring, 1.6), kDrumRadius, 0.01, 2.0),
                   0.0);
}

TEST(WallCorotation, IsZeroWithoutBeadsNearTheWall) {
  ParticleBed bed;
  bed.positions = {Vec3(0.01, 0.01, 0.0)};
  bed.species = {0};
  bed.radii = {kBeadRadius};
  EXPECT_DOUBLE_EQ(wall_corotation_fraction(bed, solid_body(bed, 2.0), kDrumRadius, 0.01, 2.0),
                   0.0);
}

TEST(WallCorotation, RejectsBadArguments) {
  const auto ring = ring_bed(1);
  const auto v = solid_body(ring, 2.0);
  EXPECT_THROW(wall_corotation_fraction(ring, {}, kDrumRadius, 0.01, 2.0), drumix::Error);
  EXPECT_THROW(wall_corotation_fraction(ring, v, kDrumRadius, 0.01, 0.0), drumix::Error);
  EXPECT_THROW(wall_corotation_fraction(ring, v, kDrumRadius, 0.0, 2.0), drumix::Error);
  EXPECT_THROW(wall_corotation_fraction(ring, v, 0.0, 0.01, 2.0), drumix::Error);
}

TEST(ConventionalCorotation, CountsBeadsNearTheShellMovingAtTheWallSpeed) {
  const auto ring = ring_bed(1);
  const double omega = 2.0;
  // A ring of beads touching the wall, turning with it: tangential speed omega (R - r), within
  // 20 % of omega R.
  EXPECT_DOUBLE_EQ(corotation_fraction(ring, solid_body(ring, omega), kDrumRadius, 0.02, omega),
                   1.0);
  // The wrong way round, at rest, or at 70 % of the wall's speed: none.
  EXPECT_DOUBLE_EQ(corotation_fraction(ring, solid_body(ring, -omega), kDrumRadius, 0.02, omega),
                   0.0);
  EXPECT_DOUBLE_EQ(corotation_fraction(ring, std::vector<Vec3>(ring.size(), Vec3::Zero()),
                                       kDrumRadius, 0.02, omega),
                   0.0);
  EXPECT_DOUBLE_EQ(
      corotation_fraction(ring, solid_body(ring, 0.7 * omega), kDrumRadius, 0.02, omega), 0.0);
  // 85 % of the wall speed is within the default 20 %, not within 10 %.
  EXPECT_DOUBLE_EQ(
      corotation_fraction(ring, solid_body(ring, 0.85 * omega), kDrumRadius, 0.02, omega), 1.0);
  EXPECT_DOUBLE_EQ(
      corotation_fraction(ring, solid_body(ring, 0.85 * omega), kDrumRadius, 0.02, omega, 0.1),
      0.0);
  EXPECT_THROW(corotation_fraction(ring, {}, kDrumRadius, 0.02, omega), drumix::Error);
  EXPECT_THROW(corotation_fraction(ring, solid_body(ring, omega), kDrumRadius, 0.02, 0.0),
               drumix::Error);
  EXPECT_THROW(corotation_fraction(ring, solid_body(ring, omega), kDrumRadius, 0.02, omega, 0.0),
               drumix::Error);
}

}  // namespace
}  // namespace mixing
