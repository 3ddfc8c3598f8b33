#include "geometry/distance_bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/plane.h"

namespace geometry {
namespace {

double exact_distance(const Triangle& tri, const Vec3& p) {
  return (p - closest_feature(tri, p).point).norm();
}

// The bound is what lets the contact loops skip a candidate, so it must never exceed the true
// distance: if it did, a touching bead would lose its wall contact.
TEST(DistanceBound, NeverExceedsTheTrueDistanceAndIsTightOverTheFace) {
  std::mt19937_64 random(20261217);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto vec = [&] { return Vec3(unit(random), unit(random), unit(random)); };
  int tight = 0;
  for (int t = 0; t < 2000; ++t) {
    Triangle tri;
    // Thin slivers as well as fat triangles, around the size of a drum mesh's facets [m].
    const Vec3 origin = 0.1 * vec();
    tri.v[0] = origin;
    tri.v[1] = origin + 0.01 * vec();
    tri.v[2] = origin + 0.01 * vec() * (t % 3 == 0 ? 0.01 : 1.0);
    const DistanceBound bound = distance_bound(tri);
    for (int s = 0; s < 50; ++s) {
      const Vec3 p = origin + 0.02 * vec();
      const double exact = exact_distance(tri, p);
      const double lower = std::sqrt(bound.squared(p));
      EXPECT_LE(lower, exact * (1.0 + 1e-12) + 1e-15) << "triangle " << t << " point " << s;
      // beyond() may skip only what the exact query finds out of reach.
      if (bound.beyond(p, 0.004)) {
        EXPECT_GT(exact, 0.004);
      }
      if (closest_feature(tri, p).feature == TriangleFeature::kFace) {
        EXPECT_NEAR(lower, exact, 1e-15);
        ++tight;
      }
    }
  }
  EXPECT_GT(tight, 1000);  // the face case was exercised
}

TEST(DistanceBound, RejectsBeyondAnEdgeEvenInThePlane) {
  Triangle tri;
  tri.v[0] = Vec3(0, 0, 0);
  tri.v[1] = Vec3(1, 0, 0);
  tri.v[2] = Vec3(0, 1, 0);
  const DistanceBound bound = distance_bound(tri);
  EXPECT_FALSE(bound.none());
  EXPECT_NEAR(bound.squared(Vec3(0.25, 0.25, 0.5)), 0.25, 1e-15);  // over the face
  EXPECT_NEAR(bound.squared(Vec3(0.5, -0.3, 0.4)), 0.25, 1e-15);   // beyond edge 0: 0.3² + 0.4²
  EXPECT_TRUE(bound.beyond(Vec3(0.5, -0.3, 0.0), 0.2));            // in the plane, 0.3 off the edge
  EXPECT_FALSE(bound.beyond(Vec3(0.5, -0.3, 0.0), 0.3 + 1e-11));
  // A point at exactly the reach is not skipped: the margin keeps ties for the exact query.
  EXPECT_FALSE(bound.beyond(Vec3(0.25, 0.25, 0.5), 0.5));
}

TEST(DistanceBound, OtherElementsAndDegenerateTrianglesAreNeverSkipped) {
  const DistanceBound plane = distance_bound(WallElement{Plane{Vec3::Zero(), Vec3::UnitZ()}});
  EXPECT_EQ(plane.squared(Vec3(5, 5, 5)), 0.0);
  EXPECT_TRUE(plane.none());
  Triangle flat;
  flat.v[0] = Vec3(0, 0, 0);
  flat.v[1] = Vec3(1, 0, 0);
  flat.v[2] = Vec3(2, 0, 0);
  EXPECT_EQ(distance_bound(WallElement{flat}).squared(Vec3(0, 3, 0)), 0.0);
  EXPECT_TRUE(distance_bound(WallElement{flat}).none());
}

}  // namespace
}  // namespace geometry
