#include "mixing/lacey.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "test_beds.h"

namespace mixing {
namespace {

using testing::random_bed;
using testing::shuffled;
using testing::split_bed;

TEST(LaceyIndex, RandomHalfAndHalfMixtureIsOne) {
  const ParticleBed bed = random_bed(50000, 0.5, 21);
  const auto result = lacey_index(bed, select_all(bed), CartesianGrid{{10, 10, 10}, {}});
  EXPECT_EQ(result.cells_total, 1000u);
  EXPECT_GE(result.mean_particles_per_cell, 45.0);
  EXPECT_NEAR(result.index, 1.0, 0.05);
}

TEST(LaceyIndex, SplitBedOnAlignedGridIsZero) {
  const ParticleBed bed = split_bed(random_bed(50000, 0.5, 22));
  const auto result = lacey_index(bed, select_all(bed), CartesianGrid{{10, 10, 10}, {}});
  EXPECT_LT(result.index, 0.05);
}

TEST(LaceyIndex, GridWhoseCellsStraddleTheSplitReadsHigher) {
  // The grid dependence the reference study warns of: on 5x5x5 the middle layer of cells
  // (x in [0.4, 0.6]) holds both species half and half, so S^2 = 4/5 p(1-p) and M = 0.2.
  const ParticleBed bed = split_bed(random_bed(50000, 0.5, 23));
  const auto aligned = lacey_index(bed, select_all(bed), CartesianGrid{{10, 10, 10}, {}});
  const auto straddling = lacey_index(bed, select_all(bed), CartesianGrid{{5, 5, 5}, {}});
  EXPECT_NEAR(straddling.index, 0.2, 0.02);
  EXPECT_GT(straddling.index, aligned.index + 0.15);
  // Several grids in one call give the same numbers.
  const auto both = lacey_indices(bed, select_all(bed),
                                  {CartesianGrid{{10, 10, 10}, {}}, CartesianGrid{{5, 5, 5}, {}}});
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[0].grid, "cartesian 10x10x10");
  EXPECT_DOUBLE_EQ(both[0].index, aligned.index);
  EXPECT_DOUBLE_EQ(both[1].index, straddling.index);
}

TEST(LaceyIndex, FormulaOnAHandCountedBed) {
  // Two cells along x: left 8 of species 0 and 2 of species 1, right 4 and 6 (count basis).
  ParticleBed bed;
  auto add = [&](double x, int species) {
    bed.positions.emplace_back(x, 0.0, 0.0);
    bed.species.push_back(static_cast<std::uint8_t>(species));
    bed.radii.push_back(0.001);
  };
  for (int i = 0; i < 10; ++i) add(0.1 + 0.01 * i, i < 8 ? 0 : 1);
  for (int i = 0; i < 10; ++i) add(0.6 + 0.01 * i, i < 4 ? 0 : 1);
  const Grid grid = CartesianGrid{{2, 1, 1}, Box{{0.0, -1.0, -1.0}, {1.0, 1.0, 1.0}}};
  const auto r = lacey_index(bed, select_all(bed), grid, {10, ConcentrationBasis::kCount});
  const double p = 8.0 / 20.0;
  const double s2 = (std::pow(0.2 - p, 2) + std::pow(0.6 - p, 2)) / 2.0;
  const double s0 = p * (1 - p);
  const double sr = s0 / 10.0;
  EXPECT_DOUBLE_EQ(r.p, p);
  EXPECT_DOUBLE_EQ(r.variance, s2);
  EXPECT_NEAR(r.index, (s0 - s2) / (s0 - sr), 1e-12);
  EXPECT_EQ(r.cells_used, 2u);
}

TEST(LaceyIndex, VolumeBasisWeighsByParticleVolume) {
  // One cell: 8 small beads (r = 1) of species 0 and 1 large bead (r = 2) of species 1 have equal
  // volume: p = 1/2 by volume, 1/9 by count.
  ParticleBed bed;
  for (int i = 0; i < 8; ++i) {
    bed.positions.emplace_back(0.1 * i, 0, 0);
    bed.species.push_back(0);
    bed.radii.push_back(1.0);
  }
  bed.positions.emplace_back(0.35, 0, 0);
  bed.species.push_back(1);
  bed.radii.push_back(2.0);
  const Grid grid = CartesianGrid{{1, 1, 1}, {}};
  EXPECT_DOUBLE_EQ(lacey_index(bed, select_all(bed), grid, {2, ConcentrationBasis::kVolume}).p,
                   0.5);
  EXPECT_DOUBLE_EQ(lacey_index(bed, select_all(bed), grid, {2, ConcentrationBasis::kCount}).p,
                   1.0 / 9.0);
}

TEST(LaceyIndex, SparseCellsAreExcludedAndReported) {
  // 2000 random particles on a 10x10x10 grid: about 2 per cell, none reaches 10 ...
  const ParticleBed sparse = random_bed(2000, 0.5, 24);
  EXPECT_THROW(lacey_index(sparse, select_all(sparse), CartesianGrid{{10, 10, 10}, {}}),
               drumix::Error);
  // ... while a dense block in one corner plus sparse particles elsewhere uses only the block.
  ParticleBed bed = random_bed(4000, 0.5, 25);
  for (std::size_t i = 0; i < 3000; ++i) bed.positions[i] *= 0.1;  // into the first cell
  const auto r = lacey_index(bed, select_all(bed), CartesianGrid{{10, 10, 10}, {}});
  EXPECT_GE(r.cells_used, 1u);
  EXPECT_GT(r.cells_excluded, 100u);
  EXPECT_EQ(r.cells_used + r.cells_excluded + r.cells_empty, r.cells_total);
  // The beads used are the dense block's 3000, less the few at its edge that fall into sparse
  // cells (the grid spans the whole bed, not the block).
  ASSERT_LE(r.particles_excluded, 4000u);
  const std::size_t used_particles = 4000 - r.particles_excluded;
  EXPECT_GE(used_particles, 2900u);
  EXPECT_LE(used_particles, 3100u);
  EXPECT_NEAR(r.mean_particles_per_cell * static_cast<double>(r.cells_used),
              static_cast<double>(used_particles), 1e-9);
  EXPECT_TRUE(std::isfinite(r.index));
}

TEST(LaceyIndex, RejectsBadGridsAndSingleSpeciesCells) {
  const ParticleBed bed = random_bed(5000, 0.5, 26);
  EXPECT_THROW(lacey_index(bed, select_all(bed), CartesianGrid{{0, 10, 10}, {}}), drumix::Error);
  EXPECT_THROW(lacey_index(bed, select_all(bed), CartesianGrid{{2000, 2000, 1000}, {}}),
               drumix::Error);
  EXPECT_THROW(lacey_index(bed, select_all(bed), CartesianGrid{{2, 2, 2}, {}}, {1}), drumix::Error);
  EXPECT_THROW(lacey_index(bed, Selection{}, CartesianGrid{{2, 2, 2}, {}}), drumix::Error);
  const ParticleBed one = random_bed(5000, 0.0, 27);
  EXPECT_THROW(lacey_index(one, select_all(one), CartesianGrid{{2, 2, 2}, {}}), drumix::Error);
}

// Random centres in a cylinder of radius 1 about the y axis, y in [0, 1].
ParticleBed random_cylinder_bed(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ParticleBed bed;
  while (bed.size() < n) {
    const double x = 2 * unit(rng) - 1;
    const double z = 2 * unit(rng) - 1;
    const double y = unit(rng);
    if (x * x + z * z > 1) continue;
    bed.positions.emplace_back(x, y, z);
    bed.species.push_back(unit(rng) < 0.5 ? 1 : 0);
    bed.radii.push_back(0.01);
  }
  return bed;
}

TEST(LaceyIndex, CylindricalGridOnRandomAndSegregatedDrum) {
  ParticleBed bed = random_cylinder_bed(40000, 28);
  const Axis axis{{0, 0, 0}, {0, 1, 0}};
  for (auto spacing : {RadialSpacing::kEqualWidth, RadialSpacing::kEqualArea}) {
    const Grid grid = CylindricalGrid{{4, 8, 5}, axis, {}, spacing};
    EXPECT_NEAR(lacey_index(bed, select_all(bed), grid).index, 1.0, 0.05);
  }
  // Species by side of the vertical plane x = 0 through the axis: sectors of 45 degrees from a
  // reference direction in that plane or perpendicular to it never straddle it.
  for (std::size_t i = 0; i < bed.size(); ++i) bed.species[i] = bed.positions[i].x() < 0 ? 0 : 1;
  const Grid grid = CylindricalGrid{{4, 8, 5}, axis, {}, RadialSpacing::kEqualArea};
  const auto r = lacey_index(bed, select_all(bed), grid);
  EXPECT_LT(r.index, 0.05);
  EXPECT_EQ(r.cells_total, 160u);
  // Equal-area rings hold about the same number of particles: all 160 cells are used.
  EXPECT_EQ(r.cells_used, 160u);
}

TEST(LaceyIndex, DoesNotDependOnParticleOrder) {
  const ParticleBed bed = random_bed(20000, 0.5, 29);
  const ParticleBed other = shuffled(bed, 7);
  const Grid grid = CartesianGrid{{8, 8, 8}, {}};
  EXPECT_NEAR(lacey_index(bed, select_all(bed), grid).index,
              lacey_index(other, select_all(other), grid).index, 1e-12);
}

}  // namespace
}  // namespace mixing
