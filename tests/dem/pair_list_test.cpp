// The cell-grid pair search on its own (issue 13): the same pairs, in the same order, as an
// O(N^2) search written out here, on random beds and any thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "core/random.h"
#include "dem/cell_grid.h"
#include "dem/pair_list.h"

namespace dem {
namespace {

using drumix::Vec3;

// `count` spheres of radius `small` or `large` (one in three), uniform in a cube of edge `side`:
// overlapping and separated pairs, and pairs just inside and outside the cutoff.
std::vector<Sphere> random_spheres(std::size_t count, double side, double small, double large,
                                   std::uint64_t seed) {
  drumix::Random random(seed);
  std::vector<Sphere> spheres;
  for (std::size_t i = 0; i < count; ++i) {
    const double x = random.uniform(0, side);
    const double y = random.uniform(0, side);
    const double z = random.uniform(0, side);
    spheres.push_back({x, y, z, random.uniform() < 1.0 / 3.0 ? large : small});
  }
  return spheres;
}

// Every pair (i, j > i) within R_i + R_j + skin, in row order: the test's own oracle.
std::vector<std::pair<std::uint32_t, std::uint32_t>> all_pairs_within(const std::vector<Sphere>& s,
                                                                      double skin) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < s.size(); ++i) {
    for (std::uint32_t j = i + 1; j < s.size(); ++j) {
      const Vec3 d(s[i].x - s[j].x, s[i].y - s[j].y, s[i].z - s[j].z);
      const double cutoff = s[i].radius + s[j].radius + skin;
      if (d.squaredNorm() <= cutoff * cutoff) pairs.emplace_back(i, j);
    }
  }
  return pairs;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_of(const PairList& list) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i + 1 < list.row_start.size(); ++i) {
    for (std::uint32_t q = list.row_start[i]; q < list.row_start[i + 1]; ++q) {
      pairs.emplace_back(i, list.partner[q]);
    }
  }
  return pairs;
}

CellGrid grid_for(const std::vector<Sphere>& spheres, double cell_size, std::size_t max_cells) {
  std::vector<Vec3> centres;
  for (const Sphere& s : spheres) centres.emplace_back(s.x, s.y, s.z);
  return CellGrid(centres, cell_size, max_cells);
}

TEST(PairList, GridSearchFindsExactlyThePairsOfTheBruteForceSearch) {
  const double skin = 0.001;
  const auto spheres = random_spheres(3000, 0.12, 0.0025, 0.005, 7);
  const auto expected = all_pairs_within(spheres, skin);
  ASSERT_GT(expected.size(), 3000u);  // enough pairs to mean something

  PairList brute_force;
  build_pair_list_by_brute_force(spheres, skin, brute_force);
  EXPECT_EQ(brute_force.rows(), spheres.size());
  EXPECT_EQ(pairs_of(brute_force), expected);

  // The engine's cells (the smallest diameter plus the skin), and cells grown by a cap on
  // their number: the reach of a bead then spans fewer, larger cells.
  for (const std::size_t max_cells : {std::size_t{8 * 3000 + 64}, std::size_t{27}}) {
    const CellGrid grid = grid_for(spheres, 2 * 0.0025 + skin, max_cells);
    for (const int threads : {1, 2, 3}) {
      PairListBuilder builder;
      PairList list;
      builder.build(grid, spheres, skin, threads, list);
      EXPECT_EQ(list.row_start, brute_force.row_start) << threads << " threads";
      EXPECT_EQ(list.partner, brute_force.partner) << threads << " threads";
    }
  }
}

TEST(PairList, ABuilderReusedForOtherBedsGivesEachItsOwnPairs) {
  const double skin = 0.0005;
  PairListBuilder builder;
  PairList list;
  // A large bed, then a small one, then a large one again: nothing of an earlier build leaks
  // into a later one through the kept working arrays.
  for (const std::size_t count : {2000u, 50u, 1500u}) {
    const auto spheres = random_spheres(count, 0.08, 0.002, 0.004, count);
    builder.build(grid_for(spheres, 2 * 0.002 + skin, 8 * count + 64), spheres, skin, 2, list);
    EXPECT_EQ(pairs_of(list), all_pairs_within(spheres, skin)) << count << " beads";
  }
  EXPECT_GT(builder.memory_bytes(), 0u);
}

TEST(PairList, NoSpheresGiveAnEmptyList) {
  PairListBuilder builder;
  PairList list;
  const std::vector<Sphere> none;
  builder.build(CellGrid(), none, 0.001, 1, list);
  EXPECT_EQ(list.size(), 0u);
  EXPECT_EQ(list.rows(), 0u);
  build_pair_list_by_brute_force(none, 0.001, list);
  EXPECT_EQ(list.size(), 0u);
}

}  // namespace
}  // namespace dem
