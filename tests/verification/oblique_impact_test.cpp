// Oblique impacts of a bead on a plane (issue 3, verification 3): the sliding branch against
// the impulse of Coulomb friction, the sticking branch at small angles.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scene_builder.h"

namespace verification {
namespace {

constexpr double kRadius = 0.005;
constexpr double kFriction = 0.1;
constexpr double kRestitution = 0.67;
constexpr double kSpeed = 0.2;  // slow: the lever arm R − δ/2 stays within 1 % of R

struct Rebound {
  double normal_in = 0.0;
  double normal_out = 0.0;
  double tangential_change = 0.0;
  double spin = 0.0;  // ω_y after [rad/s]
};

// A bead without spin hits the plane z = 0 at `angle` from the normal, in the x-z plane.
// Two LIGGGHTS quirks (spec §3) make the default model take more tangential impulse than μ times
// the normal one: the Coulomb limit uses |Fn|, and Fn turns attractive at the end of a hooke
// contact (+6 % here); and the Coulomb test ignores the damping term γt v_tr, which at the start of
// a sliding contact exceeds μ|Fn| (+4 %). `textbook` switches both off (limitForce on, tangential
// damping off) so the impulse relation of Coulomb friction holds exactly.
Rebound oblique(double angle_deg, bool textbook = true) {
  dem::Scene scene = basic_scene(kRestitution, kFriction);
  scene.contact.params.of<contact::NormalHooke>().limit_force = textbook;
  scene.contact.params.of<contact::NormalHooke>().tangential_damping = !textbook;
  scene.time_step = 1e-7;
  const double angle = angle_deg * std::numbers::pi / 180.0;
  const Vec3 v(kSpeed * std::sin(angle), 0.0, -kSpeed * std::cos(angle));
  scene.particles = {bead({0, 0, kRadius + 1e-7}, kRadius, v)};
  scene.walls = {plane_wall({0, 0, 0}, {0, 0, 1})};
  auto engine = dem::make_engine(scene);
  bool touched = false;
  for (int s = 0; s < 1000000; ++s) {
    engine->run(1);
    const bool touching = engine->particles().position[0].z() < kRadius;
    touched |= touching;
    if (touched && !touching) break;
  }
  const auto& p = engine->particles();
  return {-v.z(), p.velocity[0].z(), v.x() - p.velocity[0].x(), p.angular_velocity[0].y()};
}

TEST(ObliqueImpact, GrossSlidingTakesMuTimesTheNormalImpulse) {
  // Sliding throughout needs tan θ > (7/2) μ (1 + e) = 0.58, θ > 30°.
  for (const double angle : {40.0, 55.0, 70.0, 85.0}) {
    const Rebound r = oblique(angle);
    const double e = r.normal_out / r.normal_in;
    EXPECT_NEAR(e, 0.692, 0.005) << angle;  // §10: e = 0.6920 with limitForce
    const double expected = kFriction * (1.0 + e) * r.normal_in;
    EXPECT_NEAR(r.tangential_change, expected, 0.01 * expected) << angle;
    // Rigid-body spin from the tangential impulse, 5 Δv_t / (2R), within 2 % (the lever arm
    // R − δ/2 is ~1 % shorter than R at this speed).
    const double spin = 2.5 * r.tangential_change / kRadius;
    EXPECT_NEAR(r.spin, spin, 0.02 * spin) << angle;
  }
}

TEST(ObliqueImpact, LiggghtsDefaultsTakeMoreFrictionThanCoulomb) {
  const Rebound r = oblique(55.0, /*textbook=*/false);
  const double coulomb = kFriction * (1.0 + r.normal_out / r.normal_in) * r.normal_in;
  EXPECT_NEAR(r.normal_out / r.normal_in, kRestitution, 0.005 * kRestitution);
  EXPECT_GT(r.tangential_change, 1.05 * coulomb);
  EXPECT_LT(r.tangential_change, 1.15 * coulomb);
}

TEST(ObliqueImpact, SmallAnglesStick) {
  for (const double angle : {5.0, 10.0, 15.0}) {
    const Rebound r = oblique(angle);
    const double sliding = kFriction * (1.0 + r.normal_out / r.normal_in) * r.normal_in;
    // Less tangential impulse than sliding would give: the contact held.
    EXPECT_LT(r.tangential_change, 0.9 * sliding) << angle;
    EXPECT_GT(r.tangential_change, 0.0) << angle;
    // Spin and tangential impulse stay tied through the contact: I Δω = c m Δv_t.
    const double spin = 2.5 * r.tangential_change / kRadius;
    EXPECT_NEAR(r.spin, spin, 0.02 * std::abs(spin)) << angle;
  }
}

}  // namespace
}  // namespace verification
