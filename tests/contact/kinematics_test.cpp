#include "contact/kinematics.h"

#include <gtest/gtest.h>

namespace contact {
namespace {

using drumix::Vec3;

constexpr double kTol = 1e-12;

void expect_vec_near(const Vec3& actual, const Vec3& expected, double tol) {
  EXPECT_NEAR((actual - expected).norm(), 0.0, tol)
      << "actual " << actual.transpose() << ", expected " << expected.transpose();
}

TEST(PairKinematics, OverlappingPair) {
  const ParticleState i{{9.9e-3, 0.0, 0.0}, {-0.5, 0.1, 0.0}, {0.0, 0.0, 2.0}, 5e-3};
  const ParticleState j{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 5e-3};
  const auto k = pair_kinematics(i, j);
  ASSERT_TRUE(k.has_value());
  expect_vec_near(k->n, Vec3::UnitX(), kTol);
  EXPECT_NEAR(k->delta, 1e-4, kTol);
  EXPECT_NEAR(k->v_n, -0.5, kTol);
  EXPECT_NEAR(k->c_i, 4.95e-3, kTol);
  EXPECT_NEAR(k->c_j, 4.95e-3, kTol);
  expect_vec_near(k->omega_r, Vec3(0.0, 0.0, 1.0), kTol);
  // Slip of the two surface points at the contact, from first principles.
  const Vec3 point_i = i.velocity + i.angular_velocity.cross(-k->c_i * k->n);
  const Vec3 point_j = j.velocity + j.angular_velocity.cross(k->c_j * k->n);
  const Vec3 slip = point_i - point_j;
  expect_vec_near(k->v_tr, slip - slip.dot(k->n) * k->n, kTol);
  expect_vec_near(k->v_tr, Vec3(0.0, 0.1 - 3.0 * 4.95e-3, 0.0), kTol);
}

TEST(PairKinematics, NormalPointsFromJToI) {
  const ParticleState i{{0.0, 0.0, 0.0}, Vec3::Zero(), Vec3::Zero(), 2e-3};
  const ParticleState j{{0.0, 3e-3, 4e-3}, Vec3::Zero(), Vec3::Zero(), 4e-3};
  const auto k = pair_kinematics(i, j);
  ASSERT_TRUE(k.has_value());
  expect_vec_near(k->n, Vec3(0.0, -0.6, -0.8), kTol);
  EXPECT_NEAR(k->delta, 1e-3, kTol);
  EXPECT_NEAR(k->c_i, 1.5e-3, kTol);
  EXPECT_NEAR(k->c_j, 3.5e-3, kTol);
}

TEST(PairKinematics, NoContact) {
  const ParticleState i{{1.0e-2, 0.0, 0.0}, Vec3::Zero(), Vec3::Zero(), 5e-3};
  const ParticleState j{{0.0, 0.0, 0.0}, Vec3::Zero(), Vec3::Zero(), 5e-3};
  EXPECT_FALSE(pair_kinematics(i, j).has_value());  // touching, δ = 0
  const ParticleState same = j;
  EXPECT_FALSE(pair_kinematics(j, same).has_value());  // coincident centres
}

TEST(WallKinematics, PlaneBelow) {
  const ParticleState i{{0.0, 0.0, 4.9e-3}, {0.0, 0.0, -1.0}, {0.0, 1.0, 0.0}, 5e-3};
  const auto k = wall_kinematics(i, Vec3::Zero(), Vec3(0.2, 0.0, 0.0));
  ASSERT_TRUE(k.has_value());
  const double c = 4.95e-3;
  expect_vec_near(k->n, Vec3::UnitZ(), kTol);
  EXPECT_NEAR(k->delta, 1e-4, kTol);
  EXPECT_NEAR(k->v_n, -1.0, kTol);
  EXPECT_NEAR(k->c_i, c, kTol);  // R − δ/2, not the distance to the wall
  EXPECT_EQ(k->c_j, 0.0);
  expect_vec_near(k->v_tr, Vec3(-0.2 - c, 0.0, 0.0), kTol);
  expect_vec_near(k->omega_r, Vec3(0.0, c / 4.9e-3, 0.0), kTol);  // (c_i/r) ω_i
}

TEST(WallKinematics, NoContact) {
  const ParticleState i{{0.0, 0.0, 5e-3}, Vec3::Zero(), Vec3::Zero(), 5e-3};
  EXPECT_FALSE(wall_kinematics(i, Vec3::Zero(), Vec3::Zero()).has_value());
  EXPECT_FALSE(wall_kinematics(i, i.position, Vec3::Zero()).has_value());
}

TEST(PairQuantities, PairAndWall) {
  const PairQuantities pp = pair_quantities(5e-3, 2.0, 2.5e-3, 0.5);
  EXPECT_NEAR(pp.r_eff, 5e-3 * 2.5e-3 / 7.5e-3, 1e-15);
  EXPECT_NEAR(pp.m_eff, 0.4, 1e-15);
  const double a = 2.0 * 25e-6;
  const double b = 0.5 * 6.25e-6;
  EXPECT_NEAR(pp.rolling_inertia, 1.4 * a * b / (a + b), 1e-18);
  const PairQuantities pw = wall_quantities(5e-3, 2.0);
  EXPECT_EQ(pw.r_eff, 5e-3);
  EXPECT_EQ(pw.m_eff, 2.0);
  EXPECT_NEAR(pw.rolling_inertia, 1.4 * 2.0 * 25e-6, 1e-18);
  EXPECT_NEAR(lever_arm(5e-3, 1e-4), 4.95e-3, 1e-15);
}

}  // namespace
}  // namespace contact
