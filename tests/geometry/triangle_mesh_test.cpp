#include "geometry/triangle_mesh.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>

#include "geometry/oriented_box.h"
#include "geometry/plane.h"

namespace geometry {
namespace {

using Facets = std::vector<std::array<Vec3, 3>>;

// The square [0, 1]² at z = 0.2 split into n × n cells of two triangles each.
Facets flat_square(int n) {
  Facets out;
  const double h = 1.0 / n;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Vec3 a(i * h, j * h, 0.2), b((i + 1) * h, j * h, 0.2), c((i + 1) * h, (j + 1) * h, 0.2),
          d(i * h, (j + 1) * h, 0.2);
      out.push_back({a, b, c});
      out.push_back({a, d, c});  // the opposite winding: build_mesh must not care
    }
  }
  return out;
}

// The box [−0.5, 0.5] × [−0.3, 0.3] × [−0.2, 0.2] with each face split into n × n cells of two
// triangles.
Facets box_mesh(int n, const Vec3& half) {
  Facets out;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    for (const double side : {-1.0, 1.0}) {
      const auto corner = [&](double su, double sw) {
        Vec3 p;
        p[axis] = side * half[axis];
        p[u] = su * half[u];
        p[w] = sw * half[w];
        return p;
      };
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          const double u0 = -1 + 2.0 * i / n, u1 = -1 + 2.0 * (i + 1) / n;
          const double w0 = -1 + 2.0 * j / n, w1 = -1 + 2.0 * (j + 1) / n;
          out.push_back({corner(u0, w0), corner(u1, w0), corner(u1, w1)});
          out.push_back({corner(u0, w0), corner(u1, w1), corner(u0, w1)});
        }
      }
    }
  }
  return out;
}

struct Hits {
  int count = 0;
  ClosestPoint first;
};

Hits contacts(const std::vector<Triangle>& mesh, const Vec3& p, double reach) {
  Hits hits;
  for (const Triangle& t : mesh) {
    if (const auto c = closest_point(t, p, reach)) {
      if (hits.count++ == 0) hits.first = *c;
    }
  }
  return hits;
}

TEST(TriangleMesh, TwoTriangleSquareFlags) {
  const auto mesh = build_mesh(flat_square(1));
  ASSERT_EQ(mesh.size(), 2u);
  // The diagonal (a–c) is inactive on both; the four boundary edges are active.
  EXPECT_EQ(mesh[0].active_edges, 0b011);  // a→b, b→c; c→a is the diagonal
  EXPECT_EQ(mesh[1].active_edges, 0b011);  // a→d, d→c
  // Boundary vertices are real corners of the open patch: each on exactly one triangle.
  EXPECT_EQ(mesh[0].active_vertices, 0b111);
  EXPECT_EQ(mesh[1].active_vertices, 0b010);  // d; a and c belong to triangle 0
  EXPECT_EQ(mesh[0].seam_edges, 0b100);       // triangle 0 closes the diagonal
  EXPECT_EQ(mesh[1].seam_edges, 0);
}

TEST(TriangleMesh, CentresRightOverSeamsGetOneContact) {
  const auto two = build_mesh(flat_square(1));
  const auto eight = build_mesh(flat_square(2));
  for (const double h : {0.1, -0.05}) {
    EXPECT_EQ(contacts(two, Vec3(0.5, 0.5, 0.2 + h), 0.2).count, 1);    // over the diagonal
    EXPECT_EQ(contacts(two, Vec3(0.3, 0.3, 0.2 + h), 0.2).count, 1);    // over the diagonal
    EXPECT_EQ(contacts(eight, Vec3(0.5, 0.5, 0.2 + h), 0.2).count, 1);  // over the flat vertex
    EXPECT_EQ(contacts(eight, Vec3(0.5, 0.2, 0.2 + h), 0.2).count, 1);  // over an inner edge
    const Hits hits = contacts(eight, Vec3(0.5, 0.5, 0.2 + h), 0.2);
    EXPECT_NEAR(hits.first.distance, std::abs(h), 1e-15);
  }
}

TEST(TriangleMesh, WeldsNearbyVerticesAndDropsDegenerates) {
  Facets f = flat_square(1);
  f[1][0] += Vec3(1e-9, 0, 0);  // a, slightly off: welded
  f.push_back({Vec3(0, 0, 0.2), Vec3(1e-9, 0, 0.2), Vec3(0.5, 0.5, 0.2)});  // collapses
  const auto mesh = build_mesh(f);
  ASSERT_EQ(mesh.size(), 2u);
  EXPECT_EQ(mesh[1].v[0], mesh[0].v[0]);  // bit-identical after welding
  EXPECT_EQ(mesh[1].active_edges, 0b011);
}

TEST(TriangleMesh, FlatPatchesGiveExactlyOneContactLikeThePlane) {
  const Plane plane{Vec3(0, 0, 0.2), Vec3::UnitZ()};
  const double reach = 0.15;
  for (const int n : {1, 2}) {  // 2 and 8 triangles
    const auto mesh = build_mesh(flat_square(n));
    ASSERT_EQ(mesh.size(), static_cast<std::size_t>(2 * n * n));
    std::mt19937 rng(42 + n);
    std::uniform_real_distribution<double> in_square(0.02, 0.98), height(-reach, reach);
    for (int i = 0; i < 200; ++i) {
      const Vec3 p(in_square(rng), in_square(rng), 0.2 + height(rng));
      const Hits hits = contacts(mesh, p, reach);
      const auto want = closest_point(plane, p, reach);
      ASSERT_TRUE(want);
      ASSERT_EQ(hits.count, 1) << n << " " << p.transpose();
      EXPECT_NEAR((hits.first.point - want->point).norm(), 0.0, 1e-14);
      // The normal is diff / distance: its rounding grows as the distance shrinks.
      EXPECT_NEAR((hits.first.normal - want->normal).norm(), 0.0, 1e-15 / want->distance);
      EXPECT_NEAR(hits.first.distance, want->distance, 1e-14);
    }
  }
  // The inner vertex of the 2 × 2 patch is flat, hence inactive everywhere.
  const auto mesh = build_mesh(flat_square(2));
  const Vec3 centre(0.5, 0.5, 0.2);
  for (const Triangle& t : mesh) {
    for (int k = 0; k < 3; ++k) {
      if (t.v[k] == centre) {
        EXPECT_FALSE(t.active_vertices & (1u << k));
      }
    }
  }
}

TEST(TriangleMesh, ClosedBoxGivesExactlyOneContactLikeTheSolidBox) {
  const Vec3 half(0.5, 0.3, 0.2);
  const OrientedBox solid{Vec3::Zero(), half};
  const double reach = 0.25;
  for (const int n : {1, 2}) {  // 12 and 48 triangles
    const auto mesh = build_mesh(box_mesh(n, half));
    ASSERT_EQ(mesh.size(), static_cast<std::size_t>(12 * n * n));
    // Every edge of the box is active on exactly one triangle, every corner on exactly one.
    int active_edges = 0, active_vertices = 0;
    for (const Triangle& t : mesh) {
      active_edges += std::popcount(t.active_edges);
      active_vertices += std::popcount(t.active_vertices);
    }
    EXPECT_EQ(active_edges, 12 * n);
    EXPECT_EQ(active_vertices, 8 + 12 * (n - 1));  // corners and mid-edge vertices
    // Named spots: over faces (near edges too), over edges, over corners.
    const Vec3 spots[] = {{0.0, 0.0, 0.3},  {0.45, 0.1, 0.3},      {0.49, 0.29, 0.21},
                          {0.6, 0.0, 0.25}, {0.6, 0.35, 0.0},      {0.55, -0.1, -0.3},
                          {0.6, 0.4, 0.3},  {-0.55, -0.35, -0.25}, {0.1, -0.31, 0.05}};
    for (const Vec3& p : spots) {
      const Hits hits = contacts(mesh, p, reach);
      const auto want = closest_point(solid, p, reach);
      ASSERT_TRUE(want) << p.transpose();
      ASSERT_EQ(hits.count, 1) << n << ": " << p.transpose();
      EXPECT_NEAR(hits.first.distance, want->distance, 1e-14);
      EXPECT_NEAR((hits.first.normal - want->normal).norm(), 0.0, 1e-15 / want->distance);
    }
    // Random centres all around the box, within reach from outside.
    std::mt19937 rng(3 + n);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int tested = 0;
    while (tested < 2000) {
      const Vec3 p = (half + Vec3::Constant(reach)).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
      const auto want = closest_point(solid, p, reach);
      if (!want || want->inside) continue;
      ++tested;
      const Hits hits = contacts(mesh, p, reach);
      ASSERT_EQ(hits.count, 1) << n << ": " << p.transpose();
      EXPECT_NEAR(hits.first.distance, want->distance, 1e-14);
    }
  }
}

TEST(TriangleMesh, ConcaveCornerTouchesBothWalls) {
  // A floor and a wall meeting at a right angle, seen from the open side: a sphere in the corner
  // touches both, once each.
  const Facets f = {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)},
                    {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)},
                    {Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(0, 1, 1)},
                    {Vec3(0, 0, 0), Vec3(0, 1, 1), Vec3(0, 0, 1)}};
  const auto mesh = build_mesh(f);
  EXPECT_EQ(contacts(mesh, Vec3(0.1, 0.5, 0.12), 0.2).count, 2);
  EXPECT_EQ(contacts(mesh, Vec3(0.6, 0.4, 0.12), 0.2).count, 1);
}

}  // namespace
}  // namespace geometry
