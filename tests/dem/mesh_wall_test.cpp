// Triangle-mesh walls in the engine: a flat triangulated floor must act exactly like the plane it
// approximates — one contact at a time whatever triangle, edge or vertex lies under the bead, and
// one tangential history across all of them.
#include <gtest/gtest.h>

#include "../verification/scene_builder.h"
#include "geometry/triangle_mesh.h"

namespace dem {
namespace {

using drumix::Vec3;
using verification::basic_scene;
using verification::bead;
using verification::plane_wall;

// The square [-0.1, 0.1]^2 at z = 0 split into n x n squares of two triangles each.
Wall triangulated_floor(int n, bool shared_history) {
  std::vector<std::array<Vec3, 3>> triangles;
  const double h = 0.2 / n;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Vec3 a(-0.1 + i * h, -0.1 + j * h, 0), b = a + Vec3(h, 0, 0), c = a + Vec3(h, h, 0),
                                                   d = a + Vec3(0, h, 0);
      triangles.push_back({a, b, c});
      triangles.push_back({a, c, d});
    }
  }
  Wall wall;
  wall.name = "mesh";
  for (const auto& t : geometry::build_mesh(triangles)) wall.elements.push_back(t);
  if (shared_history) wall.history_groups.assign(wall.elements.size(), 0);
  return wall;
}

std::unique_ptr<Engine> launched(const Wall& floor) {
  Scene scene = basic_scene(0.67, 0.5);
  scene.gravity = Vec3(0, 0, -9.81);
  scene.time_step = 1e-6;
  // Launched diagonally so that it crosses triangle faces, edges and the squares' corners.
  scene.particles = {bead({-0.0493, -0.0511, 0.0049987}, 0.005, Vec3(0.3, 0.3, 0))};
  scene.walls = {floor};
  return make_engine(scene);
}

TEST(MeshWall, FlatTriangulatedFloorActsLikeThePlane) {
  auto plane = launched(plane_wall({0, 0, 0}, {0, 0, 1}));
  auto mesh = launched(triangulated_floor(40, /*shared_history=*/true));  // 5 mm squares
  for (int block = 0; block < 60; ++block) {  // 0.06 s: sliding, then rolling over 16 squares
    plane->run(1000);
    mesh->run(1000);
    ASSERT_EQ(mesh->wall_contact_count(), 1u) << "t = " << mesh->time();
    const auto& a = plane->particles();
    const auto& b = mesh->particles();
    ASSERT_NEAR((a.position[0] - b.position[0]).norm(), 0.0, 1e-9) << "t = " << mesh->time();
    ASSERT_NEAR((a.velocity[0] - b.velocity[0]).norm(), 0.0, 1e-7) << "t = " << mesh->time();
  }
  // It crossed two squares in x and in y, over edges, diagonals and corners, and rolls at 5/7 of
  // its speed.
  EXPECT_GT(mesh->particles().position[0].x() + 0.0493, 2 * 0.005);
  EXPECT_NEAR(mesh->particles().velocity[0].norm(), 5.0 / 7.0 * 0.3 * std::sqrt(2.0), 1e-3);
}

TEST(MeshWall, BeadExactlyOverAVertexOfAFlatMeshGetsOneContact) {
  // (-0.05, -0.05) is a vertex shared by six triangles of the 8 x 8 floor, and (-0.05, -0.03) lies
  // on an edge between two squares: exact ties that two triangles both claim.
  for (const Vec3& at : {Vec3(-0.05, -0.05, 0.0049), Vec3(-0.05, -0.03, 0.0049)}) {
    Scene scene = basic_scene(0.67, 0.5);
    scene.time_step = 1e-6;
    scene.particles = {bead(at, 0.005)};
    scene.walls = {triangulated_floor(8, /*shared_history=*/true)};
    auto engine = make_engine(scene);
    EXPECT_EQ(engine->wall_contact_count(), 1u);
    engine->run(1);
    // The same push as the analytic plane gives: kn δ over m, for half a step.
    Scene flat = scene;
    flat.walls = {plane_wall({0, 0, 0}, {0, 0, 1})};
    auto reference = make_engine(flat);
    reference->run(1);
    EXPECT_NEAR(engine->particles().velocity[0].z(), reference->particles().velocity[0].z(), 1e-12);
  }
}

}  // namespace
}  // namespace dem
