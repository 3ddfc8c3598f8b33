#include "geometry/element.h"

#include <gtest/gtest.h>

#include <cmath>

namespace geometry {
namespace {

const WallMotion kSpinY{Vec3(0, 0, 1), Vec3::UnitY(), SpinProfile{0.0, 1.0, 2.0}};

TEST(WallElement, ClosestPointDispatches) {
  const WallElement plane = Plane{Vec3::Zero(), Vec3::UnitZ()};
  const WallElement cyl = InnerCylinder{Vec3::Zero(), Vec3::UnitZ(), 1.0, -1.0, 1.0};
  EXPECT_NEAR(closest_point(plane, Vec3(1, 2, 0.3), 1.0)->distance, 0.3, 1e-15);
  EXPECT_NEAR(closest_point(cyl, Vec3(0.9, 0, 0.3), 1.0)->distance, 0.1, 1e-15);
  EXPECT_FALSE(closest_point(cyl, Vec3(0.5, 0, 0.3), 0.2));
}

TEST(WallElement, BodyBounds) {
  const Aabb disk = body_bounds(Disk{Vec3(1, 2, 3), Vec3(0, 0.6, 0.8), 0.5});
  EXPECT_NEAR((disk.lower - Vec3(0.5, 2 - 0.4, 3 - 0.3)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((disk.upper - Vec3(1.5, 2 + 0.4, 3 + 0.3)).norm(), 0.0, 1e-15);
  const Aabb cyl = body_bounds(InnerCylinder{Vec3(0, 0, 1), Vec3::UnitY(), 0.5, -0.2, 0.3});
  EXPECT_NEAR((cyl.lower - Vec3(-0.5, -0.2, 0.5)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((cyl.upper - Vec3(0.5, 0.3, 1.5)).norm(), 0.0, 1e-15);
  const Aabb box = body_bounds(OrientedBox{Vec3(1, 1, 1), Vec3(1, 2, 3),
                                           Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).matrix()});
  EXPECT_NEAR((box.lower - Vec3(-1, 0, -2)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((box.upper - Vec3(3, 2, 4)).norm(), 0.0, 1e-15);
  Triangle tri;
  tri.v[0] = Vec3(0, 1, 2);
  tri.v[1] = Vec3(-1, 3, 0);
  tri.v[2] = Vec3(2, 0, 1);
  const Aabb t = body_bounds(tri);
  EXPECT_EQ(t.lower, Vec3(-1, 0, 0));
  EXPECT_EQ(t.upper, Vec3(2, 3, 2));
  const Aabb floor = body_bounds(Plane{Vec3(0, 0, -0.5), Vec3::UnitZ()});
  EXPECT_EQ(floor.lower.z(), -0.5);
  EXPECT_EQ(floor.upper.z(), -0.5);
  EXPECT_TRUE(std::isinf(floor.lower.x()));
  EXPECT_FALSE(body_bounds(Plane{Vec3::Zero(), Vec3(1, 1, 0).normalized()}).is_bounded());
}

TEST(WallElement, InvariantUnderRotation) {
  // Drum along y through (0, 0, 1): mantle and end disks are invariant.
  EXPECT_TRUE(invariant_under(InnerCylinder{Vec3(0, 5, 1), -Vec3::UnitY(), 0.5, 0, 1}, kSpinY));
  EXPECT_TRUE(invariant_under(OuterCylinder{Vec3(0, 5, 1), Vec3::UnitY(), 0.01, 0, 1}, kSpinY));
  EXPECT_FALSE(invariant_under(OuterCylinder{Vec3(0.1, 5, 1), Vec3::UnitY(), 0.01, 0, 1}, kSpinY));
  EXPECT_TRUE(invariant_under(Disk{Vec3(0, 0.3, 1), Vec3::UnitY(), 0.5}, kSpinY));
  EXPECT_TRUE(invariant_under(Plane{Vec3(7, 0.3, -2), Vec3::UnitY()}, kSpinY));
  // Off the axis, tilted, or not axisymmetric: rebuild neighbour lists.
  EXPECT_FALSE(invariant_under(InnerCylinder{Vec3(0, 0, 1.01), Vec3::UnitY(), 0.5, 0, 1}, kSpinY));
  EXPECT_FALSE(invariant_under(InnerCylinder{Vec3(0, 0, 1), Vec3::UnitZ(), 0.5, 0, 1}, kSpinY));
  EXPECT_FALSE(invariant_under(Disk{Vec3(0.1, 0.3, 1), Vec3::UnitY(), 0.5}, kSpinY));
  EXPECT_FALSE(invariant_under(Disk{Vec3(0, 0.3, 1), Vec3(0, 0.8, 0.6), 0.5}, kSpinY));
  EXPECT_FALSE(invariant_under(Plane{Vec3::Zero(), Vec3::UnitZ()}, kSpinY));
  EXPECT_FALSE(invariant_under(OrientedBox{Vec3(0, 0, 1), Vec3(0.1, 0.1, 0.1)}, kSpinY));
  EXPECT_FALSE(invariant_under(Triangle{}, kSpinY));
  // Anything is invariant under a static motion.
  EXPECT_TRUE(invariant_under(OrientedBox{Vec3(0, 0, 1), Vec3(0.1, 0.1, 0.1)}, WallMotion{}));
}

}  // namespace
}  // namespace geometry
