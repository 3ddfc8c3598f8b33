// The AVX2 lanes (pair forces four contacts at a time, integration four beads at a time) against
// one at a time.
#include <gtest/gtest.h>

#include <string>

#include "core/lanes.h"
#include "core/parallel.h"

#include "oracle_beds.h"

namespace verification {
namespace {

// The pair forces four contacts at a time and the integration four beads at a time (AVX2 lanes,
// Scene::lane_forces) against one at a time: every model with a lane form, on 1 and 2 threads,
// with the options that change its arithmetic (limit_force, torsion torque, separated histories
// kept), and a bed whose count is no multiple of four (the last beads integrated one at a time),
// steps the piling bed bit-identically through rebuilds: the lanes are an optimisation, never a
// change of results.
TEST(LaneForces, EveryModelWithLanesGivesTheSameBitsAsOneContactAtATime) {
  if (!drumix::lanes::kBuilt || !drumix::lanes::cpu_has_lanes()) {
    GTEST_SKIP() << "this build or CPU has no AVX2 lanes";
  }
  struct Variant {
    contact::NormalModel normal;
    contact::RollingModel rolling;
    bool limit_force;
    bool keep_separated_history;
    bool one_class = false;  // every bead the same (the lanes load the coefficients once)
    int side = 8;            // side³ beads
  };
  const Variant variants[] = {
      {contact::NormalModel::kHooke, contact::RollingModel::kNone, false, false},
      {contact::NormalModel::kHooke, contact::RollingModel::kCdt, true, false},
      {contact::NormalModel::kHertz, contact::RollingModel::kNone, false, true},
      {contact::NormalModel::kHertz, contact::RollingModel::kCdt, true, false},
      {contact::NormalModel::kHooke, contact::RollingModel::kNone, false, false, true},
      {contact::NormalModel::kHertz, contact::RollingModel::kNone, false, false, false, 7},
  };
  for (const Variant& v : variants) {
    dem::Scene scene = bidisperse_scene(false, v.side);
    scene.contact.models.normal = v.normal;
    scene.contact.models.rolling = v.rolling;
    scene.contact.params.set("limit_force", v.limit_force);
    scene.contact.params.set("torsion_torque", v.limit_force);
    if (v.keep_separated_history) {
      scene.neighbours.separated_history = dem::SeparatedHistory::kKeepUntilRebuild;
    }
    if (v.one_class) {
      for (auto& bead : scene.particles) {
        bead.radius = 0.005;
        bead.species = 0;
      }
    }
    const std::string what =
        std::string(contact::to_string(v.normal)) + " + " +
        std::string(contact::to_string(v.rolling)) +
        (v.limit_force ? ", limit_force, torsion" : "") +
        (v.keep_separated_history ? ", histories kept" : "") +
        (v.one_class ? ", one class of bead" : "") +
        (v.side != 8 ? ", " + std::to_string(v.side * v.side * v.side) + " beads" : "");
    scene.lane_forces = false;
    auto one_at_a_time = dem::make_engine(scene);
    EXPECT_FALSE(one_at_a_time->uses_lanes());
    one_at_a_time->run(3000);
    ASSERT_GT(one_at_a_time->neighbour_builds(), 3u) << what;
    ASSERT_GT(one_at_a_time->contacts().size(), 200u) << what;
    scene.lane_forces = true;
    for (int threads : {1, 2}) {
      auto lanes = dem::make_engine(scene);
      EXPECT_TRUE(lanes->uses_lanes()) << what;
      lanes->set_threads(threads);
      lanes->run(3000);
      expect_identical(*one_at_a_time, *lanes,
                       what + ", lanes on " + std::to_string(threads) + " thread(s)");
    }
  }
  // A model without a lane form (epsd2) computes one contact at a time, and still integrates
  // in lanes, with the same bits.
  EXPECT_FALSE(dem::make_engine(bidisperse_scene(false, 4))->uses_lanes());
  dem::Scene epsd2 = bidisperse_scene(false, 7);
  epsd2.lane_forces = false;
  auto scalar = dem::make_engine(epsd2);
  scalar->run(3000);
  ASSERT_GT(scalar->neighbour_builds(), 3u);
  epsd2.lane_forces = true;
  for (int threads : {1, 2}) {
    auto lanes = dem::make_engine(epsd2);
    lanes->set_threads(threads);
    lanes->run(3000);
    expect_identical(*scalar, *lanes,
                     "epsd2, integration in lanes on " + std::to_string(threads) + " thread(s)");
  }
}

}  // namespace
}  // namespace verification
