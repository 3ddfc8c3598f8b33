#include <gtest/gtest.h>

#include <cmath>

#include "geometry/disk.h"
#include "geometry/inner_cylinder.h"
#include "geometry/oriented_box.h"
#include "geometry/outer_cylinder.h"
#include "geometry/plane.h"
#include "geometry/triangle.h"

namespace geometry {
namespace {

constexpr double kTol = 1e-14;

void expect_vec(const Vec3& got, const Vec3& want) {
  EXPECT_NEAR((got - want).norm(), 0.0, kTol) << got.transpose() << " vs " << want.transpose();
}

void expect_contact(const std::optional<ClosestPoint>& c, const Vec3& point, const Vec3& normal,
                    double distance) {
  ASSERT_TRUE(c.has_value());
  expect_vec(c->point, point);
  expect_vec(c->normal, normal);
  EXPECT_NEAR(c->distance, distance, kTol);
}

TEST(Plane, TwoSidedWithCutOff) {
  const Plane plane{Vec3(0, 0, 1), Vec3::UnitZ()};
  expect_contact(closest_point(plane, Vec3(3, 4, 1.25), 1.0), Vec3(3, 4, 1), Vec3::UnitZ(), 0.25);
  expect_contact(closest_point(plane, Vec3(3, 4, 0.5), 1.0), Vec3(3, 4, 1), -Vec3::UnitZ(), 0.5);
  EXPECT_FALSE(closest_point(plane, Vec3(3, 4, 2.5), 1.0));
  EXPECT_FALSE(closest_point(plane, Vec3(3, 4, 1.0), 1.0));  // on the plane: no normal
  const Plane tilted{Vec3::Zero(), Vec3(1, 1, 0).normalized()};
  expect_contact(closest_point(tilted, Vec3(1, 1, 5), 2.0), Vec3(0, 0, 5), tilted.normal,
                 std::sqrt(2.0));
}

TEST(Disk, FaceAndRim) {
  const Disk disk{Vec3(0, 0, 2), Vec3::UnitZ(), 0.5};
  expect_contact(closest_point(disk, Vec3(0.3, 0, 2.1), 1.0), Vec3(0.3, 0, 2), Vec3::UnitZ(), 0.1);
  expect_contact(closest_point(disk, Vec3(0, 0.2, 1.7), 1.0), Vec3(0, 0.2, 2), -Vec3::UnitZ(), 0.3);
  // Beyond the rim: closest point on the rim, oblique normal.
  expect_contact(closest_point(disk, Vec3(0.8, 0, 2.4), 1.0), Vec3(0.5, 0, 2), Vec3(0.6, 0, 0.8),
                 0.5);
  // In the disk's plane, outside it.
  expect_contact(closest_point(disk, Vec3(0, -0.7, 2), 1.0), Vec3(0, -0.5, 2), -Vec3::UnitY(), 0.2);
  EXPECT_FALSE(closest_point(disk, Vec3(0.8, 0, 2.4), 0.49));
  EXPECT_FALSE(closest_point(disk, Vec3(0, 0, 3.5), 1.0));
  EXPECT_FALSE(closest_point(disk, Vec3(0.1, 0, 2), 1.0));  // on the disk
}

TEST(InnerCylinder, InsideAndOutsideItsAxialRange) {
  const InnerCylinder drum{Vec3(1, 0, 0), Vec3::UnitY(), 0.5, -0.2, 0.3};
  // 0.4 from the axis in direction x: wall at x = 1.5, normal back towards the axis.
  expect_contact(closest_point(drum, Vec3(1.4, 0.1, 0), 0.2), Vec3(1.5, 0.1, 0), -Vec3::UnitX(),
                 0.1);
  expect_contact(closest_point(drum, Vec3(1, -0.2, -0.3), 0.5), Vec3(1, -0.2, -0.5), Vec3::UnitZ(),
                 0.2);
  // Centre outside the radius: the point is still radially out, the normal points to the centre.
  expect_contact(closest_point(drum, Vec3(1.55, 0, 0), 0.2), Vec3(1.5, 0, 0), Vec3::UnitX(), 0.05);
  EXPECT_FALSE(closest_point(drum, Vec3(1.4, 0.31, 0), 1.0));   // beyond s_max
  EXPECT_FALSE(closest_point(drum, Vec3(1.4, -0.21, 0), 1.0));  // below s_min
  EXPECT_FALSE(closest_point(drum, Vec3(1.2, 0, 0), 0.25));     // 0.3 away: cut off
  EXPECT_FALSE(closest_point(drum, Vec3(1, 0, 0), 1.0));        // on the axis
}

TEST(OuterCylinder, ShaftPushesOutwardFromOutsideAndInside) {
  const OuterCylinder shaft{Vec3(0, 0, 0), Vec3::UnitY(), 0.01, 0.0, 0.14};
  // 15 mm from the axis along x: surface at x = 10 mm, normal outward, 5 mm away.
  const auto out = closest_point(shaft, Vec3(0.015, 0.07, 0), 0.01);
  ASSERT_TRUE(out);
  expect_vec(out->point, Vec3(0.01, 0.07, 0));
  expect_vec(out->normal, Vec3::UnitX());
  EXPECT_NEAR(out->distance, 0.005, kTol);
  EXPECT_FALSE(out->inside);
  EXPECT_NEAR(overlap(*out, 0.006), 0.001, kTol);
  // A centre inside the rod overlaps by radius + depth whatever the cut-off, normal outward.
  const auto in = closest_point(shaft, Vec3(0, 0.07, -0.004), 1e-6);
  ASSERT_TRUE(in);
  EXPECT_TRUE(in->inside);
  expect_vec(in->normal, -Vec3::UnitZ());
  EXPECT_NEAR(overlap(*in, 0.005), 0.011, kTol);
  EXPECT_FALSE(closest_point(shaft, Vec3(0.03, 0.07, 0), 0.01));   // 20 mm away: cut off
  EXPECT_FALSE(closest_point(shaft, Vec3(0.012, 0.15, 0), 0.01));  // beyond the end plate
  EXPECT_FALSE(closest_point(shaft, Vec3(0, 0.07, 0), 1.0));       // on the axis
}

TEST(OrientedBox, FacesEdgesCornersAndInside) {
  const Eigen::Matrix3d axes = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  const OrientedBox box{Vec3(1, 2, 3), Vec3(0.5, 0.2, 0.1), axes};
  const auto world = [&](const Vec3& local) -> Vec3 { return box.center + axes * local; };
  const auto dir = [&](const Vec3& local) -> Vec3 { return axes * local.normalized(); };
  // Face +x.
  expect_contact(closest_point(box, world(Vec3(0.6, 0.1, 0.0)), 1.0), world(Vec3(0.5, 0.1, 0)),
                 dir(Vec3::UnitX()), 0.1);
  // Edge (+x, +y).
  expect_contact(closest_point(box, world(Vec3(0.8, 0.6, 0.05)), 1.0), world(Vec3(0.5, 0.2, 0.05)),
                 dir(Vec3(0.3, 0.4, 0)), 0.5);
  // Corner (−x, −y, +z).
  expect_contact(closest_point(box, world(Vec3(-0.6, -0.4, 0.3)), 1.0),
                 world(Vec3(-0.5, -0.2, 0.1)), dir(Vec3(-0.1, -0.2, 0.2)), 0.3);
  EXPECT_FALSE(closest_point(box, world(Vec3(-0.6, -0.4, 0.3)), 0.29));
  // Inside: nearest face (z, depth 0.04), outward normal, whatever the cut-off.
  const auto inside = closest_point(box, world(Vec3(0.1, 0.05, -0.06)), 0.01);
  expect_contact(inside, world(Vec3(0.1, 0.05, -0.1)), dir(-Vec3::UnitZ()), 0.04);
  EXPECT_TRUE(inside->inside);
  EXPECT_NEAR(overlap(*inside, 0.01), 0.05, kTol);
  const OrientedBox aligned{Vec3(1, 2, 3), Vec3(0.5, 0.25, 0.125)};
  EXPECT_FALSE(closest_point(aligned, Vec3(1.5, 2.1, 3.0), 1.0));     // on the surface
  EXPECT_FALSE(closest_point(aligned, Vec3(1.5, 2.25, 3.125), 1.0));  // on a corner
}

TEST(Triangle, RegionsAgainstAnalyticPoints) {
  Triangle tri;
  tri.v[0] = Vec3(0, 0, 0);
  tri.v[1] = Vec3(2, 0, 0);
  tri.v[2] = Vec3(0, 2, 0);
  expect_contact(closest_point(tri, Vec3(0.5, 0.5, 0.3), 1.0), Vec3(0.5, 0.5, 0), Vec3::UnitZ(),
                 0.3);
  expect_contact(closest_point(tri, Vec3(0.5, 0.5, -0.3), 1.0), Vec3(0.5, 0.5, 0), -Vec3::UnitZ(),
                 0.3);
  // Edge 0 (v0 → v1, y = 0).
  expect_contact(closest_point(tri, Vec3(1, -0.3, 0.4), 1.0), Vec3(1, 0, 0), Vec3(0, -0.6, 0.8),
                 0.5);
  // Edge 1 (v1 → v2, the hypotenuse).
  expect_contact(closest_point(tri, Vec3(1.5, 1.5, 0), 1.0), Vec3(1, 1, 0),
                 Vec3(1, 1, 0).normalized(), std::sqrt(0.5));
  // Edge 2 (v2 → v0, x = 0).
  expect_contact(closest_point(tri, Vec3(-0.1, 1, 0), 1.0), Vec3(0, 1, 0), -Vec3::UnitX(), 0.1);
  // Vertices.
  expect_contact(closest_point(tri, Vec3(-0.3, -0.4, 0), 1.0), Vec3(0, 0, 0), Vec3(-0.6, -0.8, 0),
                 0.5);
  expect_contact(closest_point(tri, Vec3(2.3, -0.4, 0), 1.0), Vec3(2, 0, 0), Vec3(0.6, -0.8, 0),
                 0.5);
  expect_contact(closest_point(tri, Vec3(0, 2.1, 0), 1.0), Vec3(0, 2, 0), Vec3::UnitY(), 0.1);
  EXPECT_FALSE(closest_point(tri, Vec3(0.5, 0.5, 1.3), 1.0));
  EXPECT_FALSE(closest_point(tri, Vec3(0.5, 0.5, 0), 1.0));
}

TEST(Triangle, InactiveEdgesAndVerticesGiveNothing) {
  Triangle tri;
  tri.v[0] = Vec3(0, 0, 0);
  tri.v[1] = Vec3(2, 0, 0);
  tri.v[2] = Vec3(0, 2, 0);
  tri.active_edges = 0b101;     // edge 1 inactive
  tri.active_vertices = 0b011;  // vertex 2 inactive
  EXPECT_FALSE(closest_point(tri, Vec3(1.5, 1.5, 0.1), 1.0));
  EXPECT_FALSE(closest_point(tri, Vec3(0, 2.1, 0), 1.0));
  EXPECT_TRUE(closest_point(tri, Vec3(1, -0.3, 0.4), 1.0));
  EXPECT_TRUE(closest_point(tri, Vec3(0.5, 0.5, 0.3), 1.0));  // the face always counts
  // An edge contact on the near side of the neighbour across it is that neighbour's.
  tri.active_edges = 0b111;
  tri.across_edge[0] = Vec3(0, 0, 1);  // neighbour folded down along y = 0
  EXPECT_TRUE(closest_point(tri, Vec3(1, -0.3, 0.4), 1.0));
  EXPECT_FALSE(closest_point(tri, Vec3(1, -0.3, -0.4), 1.0));
  // A vertex contact beyond a further edge of the vertex is not the vertex's.
  tri.vertex_edges[0][0] = Vec3(0, 0, 1);
  EXPECT_TRUE(closest_point(tri, Vec3(-0.3, -0.4, -0.1), 1.0));
  EXPECT_FALSE(closest_point(tri, Vec3(-0.3, -0.4, 0.1), 1.0));
}

}  // namespace
}  // namespace geometry
