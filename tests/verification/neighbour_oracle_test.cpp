// The neighbour lists against their oracles: the cell grid against the O(N^2) reference search
// (verification 8), and the wall candidates with their distance bound against querying every
// element for every bead at every step.
#include <gtest/gtest.h>

#include "oracle_beds.h"

namespace verification {
namespace {

TEST(NeighbourGrid, SameContactsAndBitIdenticalForcesAsTheReferenceSearch) {
  auto grid = dem::make_engine(bidisperse_scene(false));
  auto reference = dem::make_engine(bidisperse_scene(true));
  for (int block = 0; block < 30; ++block) {  // 0.13 s: the bed falls and piles up
    grid->run(100);
    reference->run(100);
    ASSERT_EQ(grid->contacts(), reference->contacts()) << "after " << grid->step_count();
    const auto& a = grid->particles();
    const auto& b = reference->particles();
    ASSERT_EQ(a.id, b.id);
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a.force[i], b.force[i]) << "particle " << a.id[i];
      ASSERT_EQ(a.torque[i], b.torque[i]) << "particle " << a.id[i];
      ASSERT_EQ(a.position[i], b.position[i]) << "particle " << a.id[i];
    }
  }
  EXPECT_GT(grid->contacts().size(), 250u);
  EXPECT_GT(grid->neighbour_builds(), 5u);  // several rebuilds, each with a reorder
  EXPECT_EQ(grid->neighbour_builds(), reference->neighbour_builds());
}

// The wall candidates (elements within R + skin/2 of a bead, binned on the cell grid) and the
// distance bound that skips most of them at each step against the oracle that queries every
// element for every bead exactly at every step: the same contacts, so the same bits, through
// rebuilds that the turning walls force.
TEST(WallCandidates, SameBitsAsQueryingEveryElementAtEveryStep) {
  auto grid = dem::make_engine(meshed_drum_scene(false));
  auto reference = dem::make_engine(meshed_drum_scene(true));
  std::size_t wall_contacts = 0;
  for (int block = 0; block < 60; ++block) {  // 0.2 s: the walls turn by 0.4 of a turn
    grid->run(100);
    reference->run(100);
    const std::string what = "t = " + std::to_string(grid->time());
    ASSERT_EQ(grid->wall_contact_count(), reference->wall_contact_count()) << what;
    wall_contacts += grid->wall_contact_count();
    const auto& p = grid->particles();
    const auto& q = reference->particles();
    ASSERT_EQ(p.id, q.id) << what;
    for (std::size_t i = 0; i < p.size(); ++i) {
      ASSERT_EQ(p.position[i], q.position[i]) << what << ", particle " << p.id[i];
      ASSERT_EQ(p.angular_velocity[i], q.angular_velocity[i]) << what << ", particle " << p.id[i];
    }
  }
  const dem::EngineState s = grid->state();
  const dem::EngineState t = reference->state();
  ASSERT_EQ(s.wall_histories.size(), t.wall_histories.size());
  for (std::size_t h = 0; h < s.wall_histories.size(); ++h) {
    ASSERT_EQ(s.wall_histories[h].values, t.wall_histories[h].values);
  }
  EXPECT_EQ(s.work_by_walls, t.work_by_walls);
  EXPECT_GT(wall_contacts, 1000u);           // the bed lies on the shell and the paddle
  EXPECT_GT(grid->neighbour_builds(), 10u);  // the lists ran out again and again
}

}  // namespace
}  // namespace verification
