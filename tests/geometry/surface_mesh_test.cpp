#include "geometry/surface_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace geometry {
namespace {

double area(const SurfaceMesh& mesh) {
  double total = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.points[t[0]], b = mesh.points[t[1]], c = mesh.points[t[2]];
    total += 0.5 * (b - a).cross(c - a).norm();
  }
  return total;
}

// The drum's mantle: every point on the cylinder, the area that of the inscribed prism,
// n * (2 R sin(pi / n)) * L exactly.
TEST(SurfaceMesh, ACylinderIsAPrismOnItsSurface) {
  InnerCylinder drum;
  drum.origin = Vec3(0.01, 0.0, -0.02);
  drum.axis = Vec3::UnitY();
  drum.radius = 0.14;
  drum.s_min = 0.0;
  drum.s_max = 0.28;
  SurfaceMesh mesh;
  append_surface(drum, 48, mesh);
  ASSERT_EQ(mesh.points.size(), 96u);
  ASSERT_EQ(mesh.triangles.size(), 96u);
  for (const Vec3& p : mesh.points) {
    const Vec3 r = p - drum.origin;
    const double s = r.dot(drum.axis);
    EXPECT_NEAR((r - s * drum.axis).norm(), 0.14, 1e-12);
    EXPECT_TRUE(std::abs(s) < 1e-12 || std::abs(s - 0.28) < 1e-12) << s;
  }
  EXPECT_NEAR(area(mesh), 48 * 2 * 0.14 * std::sin(std::numbers::pi / 48) * 0.28, 1e-12);
}

TEST(SurfaceMesh, ADiskIsAFanOfItsArea) {
  Disk plate;
  plate.center = Vec3(0.0, 0.28, 0.0);
  plate.normal = Vec3::UnitY();
  plate.radius = 0.14;
  SurfaceMesh mesh;
  append_surface(plate, 64, mesh);
  EXPECT_EQ(mesh.triangles.size(), 64u);
  for (const Vec3& p : mesh.points) EXPECT_NEAR(p.y(), 0.28, 1e-15);
  EXPECT_NEAR(area(mesh), 64 * 0.5 * 0.14 * 0.14 * std::sin(2 * std::numbers::pi / 64), 1e-12);
}

// A paddle: 12 triangles over its six faces, the box's area exactly, each facing outward.
TEST(SurfaceMesh, ABoxIsTwelveOutwardTriangles) {
  OrientedBox paddle;
  paddle.center = Vec3(0.05, 0.14, 0.02);
  paddle.half_extents = Vec3(0.04, 0.14, 0.002);
  const double a = 0.3;
  paddle.axes << std::cos(a), 0, -std::sin(a), 0, 1, 0, std::sin(a), 0, std::cos(a);
  SurfaceMesh mesh;
  append_surface(paddle, 8, mesh);
  ASSERT_EQ(mesh.points.size(), 8u);
  ASSERT_EQ(mesh.triangles.size(), 12u);
  const Vec3 h = paddle.half_extents;
  EXPECT_NEAR(area(mesh), 8 * (h.x() * h.y() + h.y() * h.z() + h.z() * h.x()), 1e-15);
  for (const auto& t : mesh.triangles) {
    const Vec3 p = mesh.points[t[0]], q = mesh.points[t[1]], r = mesh.points[t[2]];
    const Vec3 centroid = (p + q + r) / 3.0;
    EXPECT_GT((q - p).cross(r - p).dot(centroid - paddle.center), 0.0);
  }
}

TEST(SurfaceMesh, APlaneDrawsNothingAndATriangleItself) {
  SurfaceMesh mesh;
  append_surface(Plane{}, 16, mesh);
  EXPECT_TRUE(mesh.points.empty());
  Triangle t;
  t.v[0] = Vec3(0, 0, 0);
  t.v[1] = Vec3(1, 0, 0);
  t.v[2] = Vec3(0, 1, 0);
  append_surface(t, 16, mesh);
  ASSERT_EQ(mesh.triangles.size(), 1u);
  EXPECT_EQ(mesh.points[mesh.triangles[0][1]], Vec3(1, 0, 0));
}

}  // namespace
}  // namespace geometry
