#include "geometry/aabb.h"

#include <gtest/gtest.h>

#include <numbers>

namespace geometry {
namespace {

TEST(Aabb, EmptyExpandsToPoints) {
  Aabb box;
  EXPECT_TRUE(box.is_empty());
  EXPECT_FALSE(box.is_bounded());
  box.expand(Vec3(1, 2, 3));
  box.expand(Vec3(-1, 4, 0));
  EXPECT_EQ(box.lower, Vec3(-1, 2, 0));
  EXPECT_EQ(box.upper, Vec3(1, 4, 3));
  EXPECT_TRUE(box.contains(Vec3(0, 3, 1)));
  EXPECT_FALSE(box.contains(Vec3(0, 5, 1)));
  EXPECT_TRUE(box.overlaps(Aabb{Vec3(1, 4, 3), Vec3(2, 5, 4)}));  // touching
  EXPECT_FALSE(box.overlaps(Aabb{Vec3(1.1, 4, 3), Vec3(2, 5, 4)}));
  EXPECT_EQ(box.inflated(0.5).lower, Vec3(-1.5, 1.5, -0.5));
  EXPECT_TRUE(Aabb::everything().overlaps(box));
  EXPECT_FALSE(Aabb::everything().is_bounded());
}

TEST(Aabb, TransformedIsTheTightBoxOfTheRotatedCorners) {
  const WallMotion m{Vec3(0.5, 0, 0), Vec3(1, 2, 2).normalized(), SpinProfile{0, 0, 0.7}};
  const Aabb body{Vec3(-0.1, 0.2, 0.3), Vec3(0.4, 0.5, 0.35)};
  for (const double t : {0.0, 0.4, 2.0}) {
    Aabb expected;
    for (int k = 0; k < 8; ++k) expected.expand(m.to_world(body.corner(k), t));
    const Aabb got = transformed(body, m, t);
    EXPECT_NEAR((got.lower - expected.lower).norm(), 0.0, 1e-15);
    EXPECT_NEAR((got.upper - expected.upper).norm(), 0.0, 1e-15);
  }
  EXPECT_FALSE(transformed(Aabb::everything(), m, 1.0).is_bounded());
  const Aabb slab{Vec3(-INFINITY, -INFINITY, 0), Vec3(INFINITY, INFINITY, 0)};
  EXPECT_EQ(transformed(slab, WallMotion{}, 1.0).lower.z(), 0.0);  // static: unchanged
}

}  // namespace
}  // namespace geometry
