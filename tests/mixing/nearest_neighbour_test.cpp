#include "mixing/nearest_neighbour.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.h"
#include "mixing/region.h"
#include "test_beds.h"

namespace mixing {
namespace {

using testing::random_bed;
using testing::shuffled;
using testing::split_bed;

// The oracle: n_diff by sorting all distances, O(N^2).
std::vector<int> brute_force_neighbours(const ParticleBed& bed, const Selection& selection, int k) {
  std::vector<int> n_diff;
  std::vector<std::pair<double, std::uint32_t>> distances;
  for (auto i : selection) {
    distances.clear();
    for (std::uint32_t j = 0; j < bed.size(); ++j) {
      if (j != i) distances.emplace_back((bed.positions[j] - bed.positions[i]).squaredNorm(), j);
    }
    std::partial_sort(distances.begin(), distances.begin() + k, distances.end());
    int different = 0;
    for (int m = 0; m < k; ++m) different += bed.species[distances[m].second] != bed.species[i];
    n_diff.push_back(different);
  }
  return n_diff;
}

TEST(NearestNeighbourIndex, RandomHalfAndHalfMixtureIsOne) {
  const ParticleBed bed = random_bed(50000, 0.5, 1);
  const auto result = nearest_neighbour_index(bed, select_all(bed));
  EXPECT_EQ(result.k_used, 12);
  EXPECT_EQ(result.particles, 50000u);
  EXPECT_NEAR(result.index, 1.0, 0.02);
  EXPECT_NEAR(result.normalised, 1.0, 0.02);
}

TEST(NearestNeighbourIndex, BedSplitInHalvesIsSegregated) {
  const ParticleBed bed = split_bed(random_bed(50000, 0.5, 2));
  const auto result = nearest_neighbour_index(bed, select_all(bed));
  EXPECT_LT(result.index, 0.1);
  EXPECT_LT(result.normalised, 0.1);
}

TEST(NearestNeighbourIndex, NormalisedIsOneForRandomOneToEightMixture) {
  const ParticleBed bed = random_bed(45000, 1.0 / 9.0, 3);
  const auto result = nearest_neighbour_index(bed, select_all(bed));
  // The raw index of a random mixture is 4x(1-x) = 0.395 at x = 1/9, far from 1...
  EXPECT_NEAR(result.index, 4.0 / 9.0 * 8.0 / 9.0, 0.02);
  // ...the normalised one is 1 at any composition.
  EXPECT_NEAR(result.normalised, 1.0, 0.02);
}

TEST(NearestNeighbourIndex, KdTreeMatchesBruteForceOnWholeBedAndRegions) {
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    const ParticleBed bed = random_bed(2500, 0.4, seed);
    for (int k : {1, 6, 12, 30}) {
      const Selection all = select_all(bed);
      EXPECT_EQ(different_species_neighbours(bed, all, k), brute_force_neighbours(bed, all, k))
          << "seed " << seed << " k " << k;
    }
    Region shell{"shell", RadialShell{0.2, 0.45}, Axis{{0.5, 0.0, 0.5}, {0, 1, 0}}};
    Region box{"box", Box{{0.1, 0.1, 0.1}, {0.6, 0.7, 0.4}}, {}};
    for (const Region& region : {shell, box}) {
      const Selection selection = select_region(bed, region);
      ASSERT_GT(selection.size(), 100u);
      EXPECT_EQ(different_species_neighbours(bed, selection, 12),
                brute_force_neighbours(bed, selection, 12))
          << region.name;
    }
  }
}

TEST(NearestNeighbourIndex, DoesNotDependOnParticleOrder) {
  const ParticleBed bed = random_bed(20000, 0.3, 4);
  const ParticleBed other = shuffled(bed, 99);
  const auto a = nearest_neighbour_index(bed, select_all(bed));
  const auto b = nearest_neighbour_index(other, select_all(other));
  EXPECT_DOUBLE_EQ(a.index, b.index);
  EXPECT_DOUBLE_EQ(a.normalised, b.normalised);
  Region slab{"slab", MiddleSlab{0.2}, {}};
  const auto ra = nearest_neighbour_index(bed, select_region(bed, slab));
  const auto rb = nearest_neighbour_index(other, select_region(other, slab));
  EXPECT_EQ(ra.particles, rb.particles);
  EXPECT_DOUBLE_EQ(ra.index, rb.index);
}

TEST(NearestNeighbourIndex, CountRatioRuleScalesK) {
  // Counts n and 2n with k = 12 give 24 neighbours (the reference study's example).
  ParticleBed bed = random_bed(3000, 0.0, 5);
  for (std::size_t i = 0; i < bed.size(); ++i) bed.species[i] = i % 3 == 0 ? 1 : 0;
  NearestNeighbourOptions options{12, NeighbourRule::kScaleWithCountRatio};
  EXPECT_EQ(neighbour_count(bed, options), 24);
  const auto result = nearest_neighbour_index(bed, select_all(bed), options);
  EXPECT_EQ(result.k_used, 24);
  EXPECT_NEAR(result.normalised, 1.0, 0.03);
  // A 1:8 count ratio (1:1 volume of 10 mm and 5 mm beads) makes k = 96.
  for (std::size_t i = 0; i < bed.size(); ++i) bed.species[i] = i % 9 == 0 ? 1 : 0;
  EXPECT_EQ(neighbour_count(bed, options), 96);
}

TEST(NearestNeighbourIndex, RegionResultCountsOnlyRegionParticles) {
  const ParticleBed bed = split_bed(random_bed(20000, 0.5, 6));
  // A box deep inside the species-0 half: no particle there has a species-1 neighbour.
  Region inside{"inside", Box{{0.05, 0.05, 0.05}, {0.3, 0.95, 0.95}}, {}};
  const auto result = nearest_neighbour_index(bed, select_region(bed, inside));
  EXPECT_GT(result.particles, 4000u);
  EXPECT_DOUBLE_EQ(result.index, 0.0);
}

TEST(NearestNeighbourIndex, RejectsSingleSpeciesAndTooSmallBeds) {
  const ParticleBed one = random_bed(100, 0.0, 7);
  EXPECT_THROW(nearest_neighbour_index(one, select_all(one)), drumix::Error);
  const ParticleBed tiny = random_bed(10, 0.5, 8);
  EXPECT_THROW(nearest_neighbour_index(tiny, select_all(tiny)), drumix::Error);
  const ParticleBed bed = random_bed(100, 0.5, 9);
  EXPECT_THROW(nearest_neighbour_index(bed, Selection{}), drumix::Error);
  EXPECT_THROW(nearest_neighbour_index(bed, select_all(bed), {0, NeighbourRule::kFixed}),
               drumix::Error);
}

}  // namespace
}  // namespace mixing
