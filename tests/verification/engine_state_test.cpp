// The complete state copied out and restored, and the same scene run twice (verification 10).
#include <gtest/gtest.h>

#include <string>

#include "core/error.h"

#include "oracle_beds.h"

namespace verification {
namespace {

TEST(EngineState, RestoredEngineContinuesBitIdentically) {
  const dem::Scene scene = bidisperse_scene(false);
  auto straight = dem::make_engine(scene);
  auto first = dem::make_engine(scene);
  straight->run(1500);
  first->run(700);
  const dem::EngineState state = first->state();
  first.reset();
  auto resumed = dem::restore_engine(scene, state);
  EXPECT_EQ(resumed->step_count(), 700u);
  resumed->run(800);
  const auto& a = straight->particles();
  const auto& b = resumed->particles();
  ASSERT_EQ(a.id, b.id);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.position[i], b.position[i]) << "particle " << a.id[i];
    ASSERT_EQ(a.velocity[i], b.velocity[i]);
    ASSERT_EQ(a.angular_velocity[i], b.angular_velocity[i]);
    ASSERT_EQ(a.force[i], b.force[i]);
  }
  EXPECT_EQ(straight->state().pair_histories.size(), resumed->state().pair_histories.size());
  EXPECT_EQ(straight->energy().dissipated, resumed->energy().dissipated);
  EXPECT_EQ(straight->neighbour_builds(), resumed->neighbour_builds());
}

TEST(EngineState, SameSceneGivesBitIdenticalRuns) {
  auto a = dem::make_engine(bidisperse_scene(false));
  auto b = dem::make_engine(bidisperse_scene(false));
  a->run(500);
  b->run(500);
  EXPECT_EQ(a->particles().position, b->particles().position);
}

}  // namespace
}  // namespace verification
