// Unit behaviour of the engine: time step, contact history bookkeeping, wall switches, moving
// walls and the neighbour rebuild they trigger.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "../verification/scene_builder.h"
#include "contact/rayleigh_time.h"
#include "core/error.h"

namespace dem {
namespace {

using drumix::Vec3;
using verification::basic_scene;
using verification::bead;
using verification::glass;
using verification::plane_wall;

TEST(TimeStep, RayleighFractionOfTheSmallestBead) {
  Scene scene = basic_scene(0.67, 0.5);
  scene.particles = {bead({0, 0, 0}, 0.005), bead({0.1, 0, 0}, 0.0025)};
  // §10: 20 % of the Rayleigh time of a 2.5 mm bead is 4.42e-5 s.
  EXPECT_NEAR(scene_time_step(scene), 4.42e-5, 1e-7);
  scene.time_step = 1e-5;
  EXPECT_EQ(scene_time_step(scene), 1e-5);
}

TEST(TimeStep, WarnsAboveOneTwentiethOfTheContactTime) {
  Scene scene = basic_scene(0.67, 0.5);
  scene.particles = {bead({0, 0, 0}, 0.005)};
  scene.time_step = 1e-4;  // t_c(10 mm pair) = 1.0027e-3 s: 1/10 of it
  EXPECT_EQ(make_engine(scene)->warnings().size(), 1u);
  scene.time_step = 4e-5;
  EXPECT_TRUE(make_engine(scene)->warnings().empty());
}

TEST(SceneChecks, BadMaterialsAndTablesAreErrors) {
  Scene scene = basic_scene(0.67, 0.5);
  scene.particles = {bead({0, 0, 0}, 0.005)};
  scene.species[0].material.poisson_ratio = 0.7;
  EXPECT_THROW(make_engine(scene), drumix::Error);
  scene = basic_scene(0.67, 0.5);
  scene.particles = {bead({0, 0, 0}, 0.005, Vec3::Zero(), Vec3::Zero(), 3)};
  EXPECT_THROW(make_engine(scene), drumix::Error);
  scene = basic_scene(0.0, 0.5);
  scene.particles = {bead({0, 0, 0}, 0.005)};
  EXPECT_THROW(make_engine(scene), drumix::Error);
}

// A bidisperse pile falling into a box, with frequent or no neighbour rebuilds.
Scene falling_pile(double skin) {
  Scene scene = basic_scene(0.67, 0.5, 0.02);
  scene.contact.models.rolling = contact::RollingModel::kEpsd2;
  scene.gravity = Vec3(0, 0, -9.81);
  scene.neighbours.skin = skin;
  scene.neighbours.reorder = false;  // same summation order with and without rebuilds
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) {
        scene.particles.push_back(
            bead(Vec3(0.011 * i + 0.0055 + 1e-4 * k, 0.011 * j + 0.0055, 0.011 * k + 0.0055), 0.005,
                 Vec3(0.05 * (j - 3), 0.05 * (i - 3), 0)));
      }
  verification::add_box_walls(scene, 0.066, /*open_top=*/true);
  return scene;
}

TEST(ContactHistory, SurvivesRebuildsWhileTheContactLasts) {
  // With a skin of 0.1 mm the lists are rebuilt every few steps; with 20 cm never. If any
  // tangential or rolling history (pair or wall) were lost at a rebuild, the runs would part.
  auto often = make_engine(falling_pile(1e-4));
  auto never = make_engine(falling_pile(0.2));
  often->run(3000);
  never->run(3000);
  EXPECT_GT(often->neighbour_builds(), 100u);
  EXPECT_EQ(never->neighbour_builds(), 1u);
  EXPECT_GT(often->contacts().size(), 200u);
  EXPECT_GT(often->state().wall_histories.size(), 20u);
  EXPECT_EQ(often->particles().position, never->particles().position);
  EXPECT_EQ(often->particles().angular_velocity, never->particles().angular_velocity);
}

TEST(ContactHistory, ClearedOnSeparationByDefaultKeptInCompatibilityMode) {
  for (const auto mode : {SeparatedHistory::kClear, SeparatedHistory::kKeepUntilRebuild}) {
    Scene scene = basic_scene(0.67, 0.5);
    scene.time_step = 1e-6;
    scene.neighbours.skin = 0.01;  // large skin: no rebuild while they fly apart
    scene.neighbours.separated_history = mode;
    // An oblique collision: tangential history builds up, then the beads separate.
    scene.particles = {bead({0, 0, 0}, 0.005, Vec3(0.1, 0.05, 0)),
                       bead({0.0101, 0, 0}, 0.005, Vec3(-0.1, -0.05, 0))};
    auto engine = make_engine(scene);
    engine->run(5000);
    ASSERT_TRUE(engine->contacts().empty());
    EXPECT_EQ(engine->neighbour_builds(), 1u);
    EXPECT_EQ(engine->state().pair_histories.size(), mode == SeparatedHistory::kClear ? 0u : 1u);
  }
}

TEST(Walls, RemovedWallStopsActingAtItsTime) {
  Scene scene = basic_scene(0.67, 0.5);
  scene.gravity = Vec3(0, 0, -9.81);
  scene.time_step = 2e-5;
  scene.particles = {bead({0, 0, 0.005}, 0.005)};
  Wall floor = plane_wall({0, 0, 0}, {0, 0, 1});
  floor.removal_time = 0.1;
  scene.walls = {floor};
  auto engine = make_engine(scene);
  engine->run(4000);  // 0.08 s: resting on the floor
  EXPECT_NEAR(engine->particles().position[0].z(), 0.005, 1e-5);
  engine->run(6000);  // to 0.2 s: the floor went at 0.1 s, free fall for 0.1 s
  EXPECT_NEAR(engine->particles().velocity[0].z(), -9.81 * 0.1, 0.01);
}

TEST(Walls, RotatingPaddlePushesABeadAndTriggersRebuilds) {
  // A plate on the axis turning at 10 rad/s sweeps through a bead lying in its way.
  Scene scene = basic_scene(0.67, 0.3);
  scene.time_step = 1e-5;
  scene.particles = {bead({0.05, 0, 0.02}, 0.005)};
  Wall paddle;
  paddle.name = "paddle";
  paddle.elements = {geometry::OrientedBox{Vec3(0.05, 0, 0), Vec3(0.04, 0.02, 0.001),
                                           Eigen::Matrix3d::Identity()}};
  paddle.motion.origin = Vec3::Zero();
  paddle.motion.axis = Vec3::UnitY();
  paddle.motion.spin.omega = -10.0;  // about +y negative: x → +z
  scene.walls = {paddle};
  auto engine = make_engine(scene);
  engine->run(20000);  // 0.2 s, the plate turns 2 rad
  EXPECT_GT(engine->neighbour_builds(), 10u);
  // The bead was hit and flung away from the plate's path.
  EXPECT_GT(engine->particles().velocity[0].norm(), 0.1);
}

TEST(Stability, NonFiniteInputIsRefusedAndANonFinitePositionStopsTheRun) {
  Scene scene = basic_scene(0.67, 0.5);
  scene.time_step = 1e-5;
  scene.particles = {bead({0, 0, 0}, 0.005), bead({0.1, 0, 0}, 0.005, Vec3(std::nan(""), 0, 0))};
  EXPECT_THROW(make_engine(scene), drumix::Error);
  // A value that turns non-finite during the run (here planted in a state) stops it with a
  // clear error instead of corrupting the neighbour grid.
  scene.particles[1].velocity = Vec3(0.1, 0, 0);
  EngineState state = make_engine(scene)->state();
  state.velocity[1] = Vec3(std::numeric_limits<double>::infinity(), 0, 0);
  auto engine = restore_engine(scene, state);
  try {
    engine->run(10);
    FAIL() << "a non-finite position went unnoticed";
  } catch (const drumix::Error& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dem
