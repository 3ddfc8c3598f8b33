// The wall binning on its own (issue 13): per particle, exactly the active wall elements within
// R_i + skin (as an all-elements search finds them), sorted by history group, one slot a group.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <utility>
#include <vector>

#include "core/random.h"
#include "dem/cell_grid.h"
#include "dem/wall_candidates.h"
#include "dem/wall_elements.h"

namespace dem {
namespace {

using drumix::Vec3;

// A closed box of planes [0, 0.1]^3, a turning paddle of four triangles in two history groups
// (two flat faces of two triangles each), and a wall removed at t = 0.
std::vector<Wall> test_walls() {
  std::vector<Wall> walls;
  for (int d = 0; d < 3; ++d) {
    for (const double side : {0.0, 0.1}) {
      Wall wall;
      wall.name = "box";
      wall.elements = {
          geometry::Plane{Vec3::Constant(side), (side == 0 ? 1.0 : -1.0) * Vec3::Unit(d)}};
      walls.push_back(wall);
    }
  }
  Wall paddle;
  paddle.name = "paddle";
  const auto triangle = [](const Vec3& a, const Vec3& b, const Vec3& c) {
    geometry::Triangle t;
    t.v[0] = a;
    t.v[1] = b;
    t.v[2] = c;
    return t;
  };
  const Vec3 a(0.03, 0.05, 0.02), b(0.07, 0.05, 0.02), c(0.07, 0.05, 0.08), d(0.03, 0.05, 0.08);
  const Vec3 e(0.05, 0.03, 0.02), f(0.05, 0.07, 0.02), g(0.05, 0.07, 0.08), h(0.05, 0.03, 0.08);
  paddle.elements = {triangle(a, b, c), triangle(a, c, d), triangle(e, f, g), triangle(e, g, h)};
  paddle.history_groups = {0, 0, 1, 1};
  paddle.motion.origin = Vec3(0.05, 0.05, 0.0);
  paddle.motion.axis = Vec3::UnitZ();
  paddle.motion.spin.omega = 3.0;
  walls.push_back(paddle);
  Wall removed;
  removed.name = "splitter";
  removed.elements = {geometry::Plane{Vec3(0.05, 0, 0), Vec3::UnitX()}};
  removed.removal_time = 0.0;
  walls.push_back(removed);
  return walls;
}

TEST(WallCandidates, EachParticleGetsTheActiveElementsWithinReachInGroupOrder) {
  const std::vector<Wall> walls = test_walls();
  const WallElements elements = collect_wall_elements(walls);
  ASSERT_EQ(elements.elements.size(), 11u);
  ASSERT_EQ(elements.groups.size(), 9u);  // six planes, the paddle's two faces, the splitter
  EXPECT_FALSE(elements.moving_bounds[6].is_empty());  // only the paddle moves
  EXPECT_TRUE(elements.moving_bounds[0].is_empty());

  const double time = 0.1;  // the paddle has turned 0.3 rad
  std::vector<WallPose> poses(walls.size());
  update_wall_poses(walls, time, poses);
  ASSERT_TRUE(poses[6].moving);
  ASSERT_FALSE(poses[7].active);

  drumix::Random random(11);
  std::vector<Vec3> positions;
  std::vector<double> radius;
  for (int i = 0; i < 4000; ++i) {
    positions.emplace_back(random.uniform(0, 0.1), random.uniform(0, 0.1), random.uniform(0, 0.1));
    radius.push_back(random.uniform() < 0.5 ? 0.002 : 0.004);
  }
  const double skin = 0.001;
  const CellGrid grid(positions, 2 * 0.002 + skin, 8 * positions.size() + 64);
  WallCandidateBuilder builder;
  WallCandidates out;
  builder.build(grid, walls, elements, poses, time, positions, radius, 0.004, skin, out);

  std::size_t listed = 0;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    // Every element, each wall's body frame as the pose gives it.
    std::vector<std::uint32_t> expected;
    for (std::uint32_t e = 0; e < elements.elements.size(); ++e) {
      const WallElementRef& ref = elements.elements[e];
      const WallPose& pose = poses[ref.wall];
      if (!pose.active) continue;
      const auto& origin = walls[ref.wall].motion.origin;
      const Vec3 body = pose.moving
                            ? Vec3(origin + pose.rotation.transpose() * (positions[i] - origin))
                            : positions[i];
      if (geometry::within_reach(ref.element, body, radius[i] + skin)) expected.push_back(e);
    }
    std::stable_sort(expected.begin(), expected.end(), [&](std::uint32_t a, std::uint32_t b) {
      return elements.elements[a].group < elements.elements[b].group;
    });
    const std::vector<std::uint32_t> got(
        out.candidate_element.begin() + out.candidate_start[i],
        out.candidate_element.begin() + out.candidate_start[i + 1]);
    ASSERT_EQ(got, expected) << "particle " << i;
    listed += got.size();

    // One slot per group, each candidate in its group's slot.
    std::set<std::uint32_t> groups;
    for (const std::uint32_t e : expected) groups.insert(elements.elements[e].group);
    ASSERT_EQ(out.slot_start[i + 1] - out.slot_start[i], groups.size()) << "particle " << i;
    for (std::uint32_t c = out.candidate_start[i]; c < out.candidate_start[i + 1]; ++c) {
      const std::uint32_t slot = out.candidate_slot[c];
      ASSERT_GE(slot, out.slot_start[i]);
      ASSERT_LT(slot, out.slot_start[i + 1]);
      EXPECT_EQ(out.slot_group[slot], elements.elements[out.candidate_element[c]].group);
    }
  }
  EXPECT_GT(listed, 500u);  // box faces and paddle faces both near some particles
  EXPECT_GT(builder.memory_bytes(), 0u);

  // On several threads (each searching a range of particles): the very same lists. Without
  // OpenMP the build runs on one thread and this compares it with itself.
  for (const int threads : {2, 3, 7}) {
    WallCandidateBuilder threaded_builder;
    WallCandidates threaded;
    threaded_builder.build(grid, walls, elements, poses, time, positions, radius, 0.004, skin,
                           threaded, threads);
    EXPECT_EQ(threaded.candidate_start, out.candidate_start) << threads << " threads";
    EXPECT_EQ(threaded.candidate_element, out.candidate_element) << threads << " threads";
    EXPECT_EQ(threaded.candidate_slot, out.candidate_slot) << threads << " threads";
    EXPECT_EQ(threaded.slot_start, out.slot_start) << threads << " threads";
    EXPECT_EQ(threaded.slot_group, out.slot_group) << threads << " threads";
  }
}

TEST(WallElements, HistoryGroupsMustMatchTheElements) {
  std::vector<Wall> walls = test_walls();
  walls[6].history_groups = {0, 1};
  EXPECT_ANY_THROW(collect_wall_elements(walls));
}

}  // namespace
}  // namespace dem
