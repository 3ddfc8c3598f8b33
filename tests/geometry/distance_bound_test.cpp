#include "geometry/distance_bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>

#include "geometry/plane.h"
#include "geometry/triangle.h"

namespace geometry {
namespace {

double exact_distance(const Triangle& tri, const Vec3& p) {
  return (p - closest_feature(tri, p).point).norm();
}

// Random points and triangles around the size of a drum mesh's facets [m].
class RandomGeometry {
 public:
  explicit RandomGeometry(std::uint64_t seed) : random_(seed) {}
  Vec3 vec() { return Vec3(unit_(random_), unit_(random_), unit_(random_)); }
  // A triangle within 10 mm of its first vertex, near the origin; its third side `thin` times
  // as long (thin slivers for thin < 1).
  Triangle triangle(double thin = 1.0) {
    Triangle tri;
    tri.v[0] = 0.1 * vec();
    tri.v[1] = tri.v[0] + 0.01 * vec();
    tri.v[2] = tri.v[0] + 0.01 * vec() * thin;
    return tri;
  }

 private:
  std::mt19937_64 random_;
  std::uniform_real_distribution<double> unit_{-1.0, 1.0};
};

// The bound is what lets the contact loops skip a candidate, so it must never exceed the true
// distance: if it did, a touching bead would lose its wall contact.
TEST(DistanceBound, NeverExceedsTheTrueDistanceAndIsTightOverTheFace) {
  RandomGeometry random(20261217);
  int tight = 0;
  for (int t = 0; t < 2000; ++t) {
    // Thin slivers as well as fat triangles.
    const Triangle tri = random.triangle(t % 3 == 0 ? 0.01 : 1.0);
    const DistanceBound bound = distance_bound(tri);
    for (int s = 0; s < 50; ++s) {
      const Vec3 p = tri.v[0] + 0.02 * random.vec();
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

// A centre over a triangle's face gets its contact from the bound alone (the engine then reads
// nothing else of the triangle): the same point, normal and distance as the exact query, to
// rounding; a centre projecting outside is left to the exact query.
TEST(DistanceBound, FacePointIsTheExactQuerysFaceContact) {
  RandomGeometry random(20261218);
  constexpr double kReach = 0.004;  // a bead's radius [m]
  int over_face = 0;
  int touching = 0;
  for (int t = 0; t < 2000; ++t) {
    const Triangle tri = random.triangle();
    const DistanceBound bound = distance_bound(tri);
    for (int s = 0; s < 50; ++s) {
      const Vec3 p = tri.v[0] + 0.01 * random.vec();
      std::optional<ClosestPoint> face;
      const bool decided = bound.face_point(p, kReach, face);
      const TriangleFeature feature = closest_feature(tri, p).feature;
      const auto exact = closest_point(tri, p, kReach);
      const double true_distance = exact_distance(tri, p);
      if (!decided) {
        // Projecting outside: the closest point is on an edge or vertex (or, at a tie, on both).
        EXPECT_TRUE(feature != TriangleFeature::kFace || bound.parts(p).outside < 1e-15)
            << "triangle " << t << " point " << s;
        continue;
      }
      ++over_face;
      EXPECT_TRUE(feature == TriangleFeature::kFace ||
                  true_distance - std::abs(bound.parts(p).across) < 1e-15)
          << "triangle " << t << " point " << s;
      ASSERT_EQ(face.has_value(), exact.has_value()) << "triangle " << t << " point " << s;
      if (!face) {
        EXPECT_GT(true_distance, kReach * (1.0 - 1e-12));
        continue;
      }
      ++touching;
      EXPECT_LT((face->point - exact->point).norm(), 1e-15);
      // The exact query's normal is (p − point)/distance, whose rounding grows as p nears the
      // plane (coordinates of 0.1 m over a distance of micrometres); the bound's is the plane's.
      EXPECT_LT((face->normal - exact->normal).norm(), 1e-13 + 1e-15 / face->distance);
      EXPECT_NEAR(face->distance, exact->distance, 1e-15);
      EXPECT_FALSE(face->inside);
    }
  }
  EXPECT_GT(over_face, 5000);  // both branches were exercised
  EXPECT_GT(touching, 2000);
}

TEST(DistanceBound, FacePointLeavesOtherElementsToTheExactQuery) {
  std::optional<ClosestPoint> face;
  const DistanceBound plane = distance_bound(WallElement{Plane{Vec3::Zero(), Vec3::UnitZ()}});
  EXPECT_FALSE(plane.face_point(Vec3(0, 0, 0.001), 1.0, face));
  Triangle tri;
  tri.v[0] = Vec3(0, 0, 0);
  tri.v[1] = Vec3(1, 0, 0);
  tri.v[2] = Vec3(0, 1, 0);
  const DistanceBound bound = distance_bound(tri);
  EXPECT_FALSE(bound.face_point(Vec3(0.5, -0.1, 0.01), 1.0, face));  // beyond edge 0
  ASSERT_TRUE(bound.face_point(Vec3(0.25, 0.25, -0.1), 0.2, face));  // below the face
  ASSERT_TRUE(face.has_value());
  EXPECT_NEAR(face->distance, 0.1, 1e-15);
  EXPECT_NEAR((face->normal - Vec3(0, 0, -1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((face->point - Vec3(0.25, 0.25, 0)).norm(), 0.0, 1e-15);
  // Over the face but out of reach, or on it: decided, no contact (as the exact query).
  EXPECT_TRUE(bound.face_point(Vec3(0.25, 0.25, 0.3), 0.2, face));
  EXPECT_FALSE(face.has_value());
  EXPECT_TRUE(bound.face_point(Vec3(0.25, 0.25, 0.0), 0.2, face));
  EXPECT_FALSE(face.has_value());
}

}  // namespace
}  // namespace geometry
