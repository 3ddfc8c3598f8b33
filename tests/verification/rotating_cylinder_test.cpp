// A bead inside a rotating cylinder (issue 3, verification 9).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scene_builder.h"

namespace verification {
namespace {

constexpr double kDrumRadius = 0.1;
constexpr double kRadius = 0.005;
constexpr double kG = 9.81;

// The drum turns about +y at the angular speed of Froude number ω²R/g = froude (R the radius of
// the bead centre's path).
dem::Scene drum_scene(double froude, double mu, double mu_r = 0.0) {
  dem::Scene scene = basic_scene(0.67, mu, mu_r);
  if (mu_r > 0) scene.contact.models.rolling = contact::RollingModel::kEpsd2;
  scene.gravity = Vec3(0, 0, -kG);
  scene.time_step = 2e-5;
  dem::Wall drum;
  drum.name = "drum";
  drum.elements = {geometry::InnerCylinder{Vec3::Zero(), Vec3::UnitY(), kDrumRadius, -0.05, 0.05}};
  drum.motion.origin = Vec3::Zero();
  drum.motion.axis = Vec3::UnitY();
  drum.motion.spin.omega = std::sqrt(froude * kG / (kDrumRadius - kRadius));
  scene.walls = {drum};
  return scene;
}

// Angle of the bead centre about the axis, measured from the bottom in the sense of rotation.
double angle_from_bottom(const Vec3& x) { return std::atan2(-x.x(), -x.z()); }

TEST(RotatingCylinder, HighFrictionCarriesABeadUpTheWall) {
  dem::Scene scene = drum_scene(0.1, 0.9);
  const double path = kDrumRadius - kRadius + 1e-6;
  scene.particles = {bead({0, 0, -path}, kRadius)};
  auto engine = dem::make_engine(scene);
  double highest = 0.0;
  for (int s = 0; s < 50000; ++s) {  // 1 s
    engine->run(1);
    highest = std::max(highest, angle_from_bottom(engine->particles().position[0]));
  }
  // Rolling at 2/7 of the wall speed lifts it by 0.7 v²/g: ~6 degrees here.
  EXPECT_GT(highest * 180 / std::numbers::pi, 3.0);
  EXPECT_LT(highest * 180 / std::numbers::pi, 45.0);
  EXPECT_EQ(engine->wall_contact_count(), 1u);
}

// A bead co-rotating with the wall from the bottom: how far does it go round with the wall in
// the time of 1.5 turns, without leaving the wall? Returns the angle turned [turns].
double turns_with_the_wall(double froude, double mu_r) {
  dem::Scene scene = drum_scene(froude, 0.9, mu_r);
  const double omega = scene.walls[0].motion.spin.omega;
  const double path = kDrumRadius - kRadius;
  scene.particles = {bead({0, 0, -path}, kRadius, Vec3(-omega * path, 0, 0), Vec3(0, omega, 0))};
  auto engine = dem::make_engine(scene);
  const double turn = 2 * std::numbers::pi / omega;
  double turned = 0.0;
  double last = angle_from_bottom(engine->particles().position[0]);
  while (engine->time() < 1.5 * turn) {
    engine->run(1);
    // Off the wall: more than 0.5 mm from its path (a contact bounce is micrometres).
    if (engine->particles().position[0].norm() < path - 5e-4) break;
    const double now = angle_from_bottom(engine->particles().position[0]);
    turned += std::remainder(now - last, 2 * std::numbers::pi);
    last = now;
  }
  return turned / (2 * std::numbers::pi);
}

TEST(RotatingCylinder, AboveTheCriticalSpeedTheBeadGoesRoundWithTheWall) {
  // A bead that cannot roll (strong rolling resistance, epsd2 μ_r = 0.9) and sticks (μ = 0.9)
  // moves with the wall like a block. Friction and rolling resistance scale with the normal force
  // m(ω²R − g cos θ), and holding the bead where gravity pulls along the wall needs
  // μ Fr >= √(1 + μ²), Fr >= 1.49; so it goes round at Fr = 2 and 3...
  EXPECT_GT(turns_with_the_wall(2.0, 0.9), 1.0);
  EXPECT_GT(turns_with_the_wall(3.0, 0.9), 1.0);
  // ... and below the critical speed, Fr < 1, it leaves the wall before the top.
  EXPECT_LT(turns_with_the_wall(0.7, 0.9), 0.5);
}

TEST(RotatingCylinder, AFreelyRollingBeadSwingsLikeAPendulum) {
  // Rolling without slip on a wall turning at constant speed, the centre obeys
  // (7/5) R θ'' = −g sin θ whatever the wall speed: starting at the wall's speed v = ωR with
  // Fr = 3, energy (7/10) v² = 2.1 g R lifts it past the side, but at the top it would need
  // v² >= g R and has 0.14 g R, so it leaves the wall before going round.
  const double turned = turns_with_the_wall(3.0, 0.0);
  EXPECT_GT(turned, 0.25);
  EXPECT_LT(turned, 0.5);
}

}  // namespace
}  // namespace verification
