// Contact histories carried over a neighbour build on their own (issue 13): a pair or wall slot
// present in both lists keeps its history through a reordering of the particles, a new one
// starts from zero.
#include <gtest/gtest.h>

#include <vector>

#include "dem/history_carry.h"

namespace dem {
namespace {

// A stand-in for a contact model's history: one number, zero when new.
struct TestHistory {
  double value = 0.0;
  bool operator==(const TestHistory&) const = default;
};

// A list of `n` particles from its pairs (i < j), rows in order.
PairList list_of(std::uint32_t n,
                 const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
  PairList list;
  list.row_start.assign(n + 1, 0);
  for (const auto& [i, j] : pairs) {
    ++list.row_start[i + 1];
    list.partner.push_back(j);
  }
  for (std::uint32_t i = 0; i < n; ++i) list.row_start[i + 1] += list.row_start[i];
  return list;
}

TEST(HistoryCarry, PairsInBothListsKeepTheirHistoryNewPairsStartAtZero) {
  // Old build: particles 0..3, pairs (0,1) (0,2) (1,3) (2,3) with histories 1, 2, 3, 4.
  const PairList old_list = list_of(4, {{0, 1}, {0, 2}, {1, 3}, {2, 3}});
  const std::vector<TestHistory> old_history{{1.0}, {2.0}, {3.0}, {4.0}};
  const std::vector<std::uint8_t> old_touching{1, 0, 1, 1};
  // New build: reordered, new particle i was old particle old_index[i]; particle 4 was added
  // since (add_particles).
  const std::vector<std::uint32_t> old_index{2, 0, 3, 1, 4};
  // New pairs: (0,1) = old (0,2); (0,2) = old (2,3); (0,3) = old (1,2), not listed before;
  // (1,3) = old (0,1); (1,4) and (3,4) involve the added particle; (2,3) = old (1,3).
  const PairList list = list_of(5, {{0, 1}, {0, 2}, {0, 3}, {1, 3}, {1, 4}, {2, 3}, {3, 4}});
  const auto keep_all = [](std::uint32_t, std::uint32_t) { return true; };
  for (const int threads : {1, 2}) {
    std::vector<TestHistory> history{{9.0}};  // stale contents are replaced
    std::vector<std::uint8_t> touching{1};
    carry_pair_histories(list, old_index, old_list, old_history, old_touching, keep_all, threads,
                         history, touching);
    EXPECT_EQ(history, (std::vector<TestHistory>{{2.0}, {4.0}, {0.0}, {1.0}, {0.0}, {3.0}, {0.0}}))
        << threads << " threads";
    EXPECT_EQ(touching, (std::vector<std::uint8_t>{0, 1, 0, 1, 0, 1, 0})) << threads << " threads";
  }

  // A pair that `keep` turns down (a separated pair, in LIGGGHTS' compatibility mode) starts at
  // zero like a new one.
  std::vector<TestHistory> history;
  std::vector<std::uint8_t> touching;
  carry_pair_histories(
      list, old_index, old_list, old_history, old_touching,
      [](std::uint32_t i, std::uint32_t j) { return !(i == 0 && j == 2); }, 1, history, touching);
  EXPECT_EQ(history[1], TestHistory{});
  EXPECT_EQ(touching[1], 0);
  EXPECT_EQ(history[0], TestHistory{2.0});

  // No old list (a restore): everything starts at zero.
  carry_pair_histories(list, old_index, PairList{}, std::vector<TestHistory>{},
                       std::vector<std::uint8_t>{}, keep_all, 1, history, touching);
  EXPECT_EQ(history, std::vector<TestHistory>(7));
  EXPECT_EQ(touching, std::vector<std::uint8_t>(7, 0));
}

TEST(HistoryCarry, WallSlotsKeepTheHistoryOfTheirGroup) {
  // Old slots: particle 0 near groups 5 and 7, particle 1 near group 5.
  const std::vector<std::uint32_t> old_slot_start{0, 2, 3};
  const std::vector<std::uint32_t> old_slot_group{5, 7, 5};
  const std::vector<TestHistory> old_history{{1.0}, {2.0}, {3.0}};
  const std::vector<std::uint8_t> old_touching{1, 1, 0};
  // New build: the two particles swapped, a third added; old particle 0 is now near groups 7
  // and 8, old particle 1 near 5 still, the new one near 5.
  const std::vector<std::uint32_t> old_index{1, 0, 2};
  WallCandidates candidates;
  candidates.slot_start = {0, 1, 3, 4};
  candidates.slot_group = {5, 7, 8, 5};
  std::vector<TestHistory> history;
  std::vector<std::uint8_t> touching;
  carry_wall_histories(candidates, old_index, old_slot_start, old_slot_group, old_history,
                       old_touching, history, touching);
  EXPECT_EQ(history, (std::vector<TestHistory>{{3.0}, {2.0}, {0.0}, {0.0}}));
  EXPECT_EQ(touching, (std::vector<std::uint8_t>{0, 1, 0, 0}));

  carry_wall_histories(candidates, old_index, {}, {}, std::vector<TestHistory>{}, {}, history,
                       touching);
  EXPECT_EQ(history, std::vector<TestHistory>(4));
}

}  // namespace
}  // namespace dem
