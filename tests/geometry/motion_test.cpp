#include "geometry/motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "geometry/aabb.h"

namespace geometry {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(SpinProfile, StepStartsAtStartTime) {
  const SpinProfile s{1.0, 0.0, 2.0};
  EXPECT_EQ(s.angular_speed(0.5), 0.0);
  EXPECT_EQ(s.angular_speed(1.0), 2.0);
  EXPECT_EQ(s.angular_speed(7.0), 2.0);
  EXPECT_EQ(s.angle(0.5), 0.0);
  EXPECT_DOUBLE_EQ(s.angle(3.0), 4.0);  // 2 rad/s for 2 s
}

TEST(SpinProfile, RampIsTheAnalyticIntegral) {
  const SpinProfile s{1.0, 2.0, 3.0};
  EXPECT_EQ(s.angular_speed(0.0), 0.0);
  EXPECT_DOUBLE_EQ(s.angular_speed(2.0), 1.5);
  EXPECT_DOUBLE_EQ(s.angular_speed(3.0), 3.0);
  EXPECT_DOUBLE_EQ(s.angular_speed(4.0), 3.0);
  EXPECT_DOUBLE_EQ(s.angle(2.0), 0.75);  // ½ · 3/2 · 1²
  EXPECT_DOUBLE_EQ(s.angle(3.0), 3.0);   // ½ · 3 · 2
  EXPECT_DOUBLE_EQ(s.angle(5.0), 9.0);   // 3 + 3 · 2
  // Trapezoidal integration of the piecewise-linear speed is exact at the kinks.
  double integral = 0.0;
  const double dt = 1e-3;
  for (int i = 0; i < 4500; ++i) {
    integral += 0.5 * dt * (s.angular_speed(i * dt) + s.angular_speed((i + 1) * dt));
  }
  EXPECT_NEAR(s.angle(4.5), integral, 1e-9);
}

TEST(SpinProfile, NegativeStartTimeMeasuresFromZero) {
  const SpinProfile s{-1.0, 2.0, 2.0};
  EXPECT_DOUBLE_EQ(s.angular_speed(0.0), 1.0);
  EXPECT_EQ(s.angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(s.angle(1.0), 2.0 - 0.5);  // from 0.5 rad at t = 0 to 2 rad at t = 1
}

TEST(WallMotion, RotationIsRightHanded) {
  const WallMotion m{Vec3::Zero(), Vec3::UnitZ(), SpinProfile{0.0, 0.0, kPi / 2}};
  const Vec3 x = m.rotate_to_world(Vec3::UnitX(), 1.0);
  EXPECT_NEAR(x.x(), 0.0, 1e-15);
  EXPECT_NEAR(x.y(), 1.0, 1e-15);
  EXPECT_NEAR(x.z(), 0.0, 1e-15);
  EXPECT_TRUE(m.rotation(0.0).isApprox(Eigen::Matrix3d::Identity()));
}

TEST(WallMotion, VelocityIsOmegaCrossR) {
  const WallMotion m{Vec3(1, 2, 3), Vec3::UnitZ(), SpinProfile{0.0, 0.0, 2.0}};
  const Vec3 v = m.velocity_at(Vec3(2, 2, 5), 1.0);  // r = (1, 0, 2)
  EXPECT_DOUBLE_EQ(v.x(), 0.0);
  EXPECT_DOUBLE_EQ(v.y(), 2.0);
  EXPECT_DOUBLE_EQ(v.z(), 0.0);
  const Vec3 axis = Vec3(1, 1, 1).normalized();
  const WallMotion tilted{Vec3(0.5, 0, 0), axis, SpinProfile{0.0, 1.0, 4.0}};
  const Vec3 p(0.3, -0.2, 0.9);
  const Vec3 expected = 2.0 * axis.cross(p - Vec3(0.5, 0, 0));  // Ω(0.5) = 2
  EXPECT_TRUE(tilted.velocity_at(p, 0.5).isApprox(expected, 1e-15));
  EXPECT_EQ(WallMotion{}.velocity_at(p, 3.0), Vec3::Zero());
}

TEST(WallMotion, BodyWorldRoundTrip) {
  const WallMotion m{Vec3(0.1, -0.2, 0.3), Vec3(0, 1, 1).normalized(), SpinProfile{0, 0.5, 3}};
  const Vec3 p(0.4, 0.5, -0.6);
  for (const double t : {0.0, 0.3, 1.7, 12.0}) {
    const Vec3 w = m.to_world(p, t);
    EXPECT_NEAR((m.to_body(w, t) - p).norm(), 0.0, 1e-15);
    // Distance from the axis and axial coordinate are preserved.
    const Vec3 a = m.axis;
    EXPECT_NEAR((w - m.origin).dot(a), (p - m.origin).dot(a), 1e-15);
    EXPECT_NEAR((w - m.origin).norm(), (p - m.origin).norm(), 1e-15);
  }
  EXPECT_NEAR((m.to_world(p, 0.0) - p).norm(), 0.0, 1e-15);
  EXPECT_EQ(WallMotion{}.to_world(p, 5.0), p);  // static walls: exactly the identity
}

TEST(WallMotion, MaxDisplacementBoundsTheRealOne) {
  const WallMotion m{Vec3(0.1, 0, 0), Vec3(0, 0.6, 0.8), SpinProfile{0.2, 0.5, 5.0}};
  const Aabb box{Vec3(-0.3, 0.1, 0.0), Vec3(0.2, 0.4, 0.5)};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& [t0, t1] :
       {std::pair{0.0, 0.1}, {0.0, 0.3}, {0.25, 0.26}, {1.0, 1.001}, {1.0, 3.0}, {0.7, 0.4}}) {
    const double bound = m.max_displacement(box, t0, t1);
    double worst = 0.0;
    for (int i = 0; i < 200; ++i) {
      const Vec3 p = box.lower + (box.upper - box.lower).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
      worst = std::max(worst, (m.to_world(p, t1) - m.to_world(p, t0)).norm());
    }
    for (int k = 0; k < 8; ++k) {
      const Vec3 c = box.corner(k);
      worst = std::max(worst, (m.to_world(c, t1) - m.to_world(c, t0)).norm());
    }
    EXPECT_GE(bound, worst) << t0 << " " << t1;
    EXPECT_LE(bound, 1.6 * worst + 1e-15) << "a useful bound is not much looser";
  }
  EXPECT_EQ(m.max_displacement(box, 0.0, 0.2), 0.0);  // not yet turning
  EXPECT_EQ(WallMotion{}.max_displacement(box, 0.0, 5.0), 0.0);
  EXPECT_TRUE(std::isinf(m.max_displacement(Aabb::everything(), 0.0, 1.0)));
}

}  // namespace
}  // namespace geometry
