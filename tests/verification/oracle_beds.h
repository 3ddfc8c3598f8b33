// The beds the bit-identity tests step (the cell grid and wall lists against their oracles,
// saved and restored state, threads, AVX2 lanes), and the comparison of two engines they share.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/random.h"
#include "geometry/triangle_mesh.h"
#include "scene_builder.h"

namespace verification {

// A dense random bi-disperse bed (10 mm and 5 mm), `side`^3 beads, falling into a box under
// gravity.
inline dem::Scene bidisperse_scene(bool reference, int side = 8) {
  dem::Scene scene = basic_scene(0.67, 0.5, 0.01);
  scene.contact.models.rolling = contact::RollingModel::kEpsd2;
  scene.species.push_back({"small", glass()});
  const contact::PairCoefficients c{0.67, 0.5, 0.01, 0.0};
  scene.particle_pairs = {{c, c}, {c, c}};
  scene.wall_pairs = {{c}, {c}};
  scene.gravity = Vec3(0, 0, -9.81);
  drumix::Random random(42);
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      for (int k = 0; k < side; ++k) {
        const bool large = (i + j + k) % 3 == 0;
        const Vec3 x =
            0.0105 * Vec3(i + 0.5, j + 0.5, k + 0.5) +
            Vec3(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1)) * 2e-4;
        scene.particles.push_back(bead(x, large ? 0.005 : 0.0025,
                                       Vec3(random.normal(), random.normal(), 0) * 0.1,
                                       Vec3::Zero(), large ? 0 : 1));
      }
  add_box_walls(scene, 0.0105 * side, /*open_top=*/true);
  scene.neighbours.reference_search = reference;
  return scene;
}

// A faceted drum (radius 40 mm, 24 facets round, 2 along, 30 mm wide) with a meshed paddle across
// it and flat ends, turning at 2 turns a second about y so that the walls, not only the beads,
// run the lists out; 150 beads of 2 and 3 mm tumble inside.
inline dem::Scene meshed_drum_scene(bool reference) {
  dem::Scene scene = basic_scene(0.67, 0.5, 0.01);
  scene.contact.models.rolling = contact::RollingModel::kCdt;
  scene.gravity = Vec3(0, 0, -9.81);
  scene.neighbours.skin = 0.001;
  constexpr double kRadius = 0.04;
  constexpr double kWidth = 0.03;
  constexpr int kRound = 24;
  std::vector<std::array<Vec3, 3>> shell;
  for (int k = 0; k < kRound; ++k) {
    const double a0 = 2 * std::numbers::pi * k / kRound;
    const double a1 = 2 * std::numbers::pi * (k + 1) / kRound;
    for (int s = 0; s < 2; ++s) {
      const double y0 = kWidth * s / 2;
      const double y1 = kWidth * (s + 1) / 2;
      const Vec3 p(kRadius * std::cos(a0), y0, kRadius * std::sin(a0));
      const Vec3 q(kRadius * std::cos(a1), y0, kRadius * std::sin(a1));
      const Vec3 pu(p.x(), y1, p.z());
      const Vec3 qu(q.x(), y1, q.z());
      shell.push_back({p, q, qu});
      shell.push_back({p, qu, pu});
    }
  }
  // The paddle: a plate 10 mm high at the bottom of the shell, along the axis.
  std::vector<std::array<Vec3, 3>> paddle = {
      {Vec3(0, 0, -kRadius), Vec3(0, kWidth, -kRadius), Vec3(0, kWidth, -kRadius + 0.01)},
      {Vec3(0, 0, -kRadius), Vec3(0, kWidth, -kRadius + 0.01), Vec3(0, 0, -kRadius + 0.01)}};
  for (const std::vector<std::array<Vec3, 3>>* triangles : {&shell, &paddle}) {
    dem::Wall wall;
    wall.name = triangles == &shell ? "shell" : "paddle";
    wall.motion.axis = Vec3::UnitY();
    wall.motion.spin.omega = 4 * std::numbers::pi;
    for (const auto& t : geometry::build_mesh(*triangles)) wall.elements.push_back(t);
    scene.walls.push_back(wall);
  }
  scene.walls.push_back(plane_wall(Vec3::Zero(), Vec3::UnitY()));
  scene.walls.push_back(plane_wall(Vec3(0, kWidth, 0), -Vec3::UnitY()));
  drumix::Random random(7);
  while (scene.particles.size() < 150) {
    const double radius = scene.particles.size() % 2 ? 0.002 : 0.003;
    // In the lower half, where the bed will lie.
    const Vec3 x(random.uniform(-0.035, 0.035), random.uniform(0.004, kWidth - 0.004),
                 random.uniform(-0.035, 0.0));
    if (std::hypot(x.x(), x.z()) > kRadius - 0.004) continue;
    bool clear = true;
    for (const auto& other : scene.particles) {
      clear = clear && (other.position - x).norm() > other.radius + radius;
    }
    if (clear) scene.particles.push_back(bead(x, radius, Vec3::Zero(), Vec3::Zero()));
  }
  scene.neighbours.reference_search = reference;
  return scene;
}

// Everything two engines' particles hold, compared bit for bit.
inline void expect_identical(const dem::Engine& a, const dem::Engine& b, const std::string& what) {
  const auto& p = a.particles();
  const auto& q = b.particles();
  ASSERT_EQ(p.id, q.id) << what;
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(p.position[i], q.position[i]) << what << ", particle " << p.id[i];
    ASSERT_EQ(p.velocity[i], q.velocity[i]) << what << ", particle " << p.id[i];
    ASSERT_EQ(p.angular_velocity[i], q.angular_velocity[i]) << what << ", particle " << p.id[i];
    ASSERT_EQ(p.force[i], q.force[i]) << what << ", particle " << p.id[i];
    ASSERT_EQ(p.torque[i], q.torque[i]) << what << ", particle " << p.id[i];
  }
  const dem::EngineState s = a.state();
  const dem::EngineState t = b.state();
  ASSERT_EQ(s.pair_histories.size(), t.pair_histories.size()) << what;
  for (std::size_t h = 0; h < s.pair_histories.size(); ++h) {
    ASSERT_EQ(s.pair_histories[h].values, t.pair_histories[h].values) << what;
  }
  ASSERT_EQ(s.wall_histories.size(), t.wall_histories.size()) << what;
  EXPECT_EQ(s.work_by_walls, t.work_by_walls) << what;
  EXPECT_EQ(a.energy().dissipated, b.energy().dissipated) << what;
  EXPECT_EQ(a.neighbour_builds(), b.neighbour_builds()) << what;
}

}  // namespace verification
