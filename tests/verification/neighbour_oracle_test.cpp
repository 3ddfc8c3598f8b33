// The cell grid against the O(N^2) reference search (issue 3, verification 8), and the complete
// state copied out and restored (verification 10).
#include <gtest/gtest.h>

#include <array>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/lanes.h"
#include "core/parallel.h"
#include "core/random.h"
#include "geometry/triangle_mesh.h"
#include "scene_builder.h"

namespace verification {
namespace {

// A dense random bi-disperse bed (10 mm and 5 mm), `side`^3 beads, falling into a box under
// gravity.
dem::Scene bidisperse_scene(bool reference, int side = 8) {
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

TEST(NeighbourGrid, SameContactsAndBitIdenticalForcesAsTheReferenceSearch) {
  auto grid = dem::make_engine(bidisperse_scene(false));
  auto reference = dem::make_engine(bidisperse_scene(true));
  for (int block = 0; block < 30; ++block) {  // 0.13 s: the bed falls and piles up
    grid->run(100);
    reference->run(100);
    ASSERT_EQ(grid->contacts(), reference->contacts()) << "after " << grid->step_count();
    const auto& a = grid->particles();
    const auto& b = reference->particles();
    ASSERT_EQ(a.id, b.id);
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a.force[i], b.force[i]) << "particle " << a.id[i];
      ASSERT_EQ(a.torque[i], b.torque[i]) << "particle " << a.id[i];
      ASSERT_EQ(a.position[i], b.position[i]) << "particle " << a.id[i];
    }
  }
  EXPECT_GT(grid->contacts().size(), 250u);
  EXPECT_GT(grid->neighbour_builds(), 5u);  // several rebuilds, each with a reorder
  EXPECT_EQ(grid->neighbour_builds(), reference->neighbour_builds());
}

TEST(EngineState, RestoredEngineContinuesBitIdentically) {
  const dem::Scene scene = bidisperse_scene(false);
  auto straight = dem::make_engine(scene);
  auto first = dem::make_engine(scene);
  straight->run(1500);
  first->run(700);
  const dem::EngineState state = first->state();
  first.reset();
  auto resumed = dem::restore_engine(scene, state);
  EXPECT_EQ(resumed->step_count(), 700u);
  resumed->run(800);
  const auto& a = straight->particles();
  const auto& b = resumed->particles();
  ASSERT_EQ(a.id, b.id);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.position[i], b.position[i]) << "particle " << a.id[i];
    ASSERT_EQ(a.velocity[i], b.velocity[i]);
    ASSERT_EQ(a.angular_velocity[i], b.angular_velocity[i]);
    ASSERT_EQ(a.force[i], b.force[i]);
  }
  EXPECT_EQ(straight->state().pair_histories.size(), resumed->state().pair_histories.size());
  EXPECT_EQ(straight->energy().dissipated, resumed->energy().dissipated);
  EXPECT_EQ(straight->neighbour_builds(), resumed->neighbour_builds());
}

TEST(EngineState, SameSceneGivesBitIdenticalRuns) {
  auto a = dem::make_engine(bidisperse_scene(false));
  auto b = dem::make_engine(bidisperse_scene(false));
  a->run(500);
  b->run(500);
  EXPECT_EQ(a->particles().position, b->particles().position);
}

// Everything two engines' particles hold, compared bit for bit.
void expect_identical(const dem::Engine& a, const dem::Engine& b, const std::string& what) {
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

// Threads inside a job (issue 13): 1, 2, 3 and 4 threads step a falling, piling bed of 1 728
// beads with rolling friction (history in both models) bit-identically (0.13 s: it piles up),
// through rebuilds, and an engine checkpointed on 2 threads continues on 3 exactly as one that
// never stopped.
TEST(ThreadedStepping, EveryThreadCountGivesTheSameBitsAsOne) {
  const dem::Scene scene = bidisperse_scene(false, 12);
  auto serial = dem::make_engine(scene);
  serial->run(3000);
  ASSERT_GT(serial->neighbour_builds(), 3u);
  ASSERT_GT(serial->contacts().size(), 800u);
  for (int threads : {2, 3, 4}) {
    auto threaded = dem::make_engine(scene);
    threaded->set_threads(threads);
    EXPECT_EQ(threaded->threads(), drumix::kHaveThreads ? threads : 1);
    threaded->run(3000);
    expect_identical(*serial, *threaded, std::to_string(threads) + " threads");
  }
  auto first = dem::make_engine(scene);
  first->set_threads(2);
  first->run(1300);
  auto resumed = dem::restore_engine(scene, first->state());
  resumed->set_threads(3);
  resumed->run(1700);
  expect_identical(*serial, *resumed, "2 threads, then resumed on 3");
  EXPECT_THROW(resumed->set_threads(0), drumix::Error);
}

// The pair forces four contacts at a time and the integration four beads at a time (AVX2 lanes,
// Scene::lane_forces) against one at a time: every model with a lane form, on 1 and 2 threads,
// with the options that change its arithmetic (limit_force, torsion torque, separated histories
// kept), and a bed whose count is no multiple of four (the last beads integrated one at a time),
// steps the piling bed bit-identically through rebuilds: the lanes are an optimisation, never a
// change of results.
TEST(LaneForces, EveryModelWithLanesGivesTheSameBitsAsOneContactAtATime) {
  if (!drumix::lanes::kBuilt || !drumix::lanes::cpu_has_lanes()) {
    GTEST_SKIP() << "this build or CPU has no AVX2 lanes";
  }
  struct Variant {
    contact::NormalModel normal;
    contact::RollingModel rolling;
    bool limit_force;
    bool keep_separated_history;
    bool one_class = false;  // every bead the same (the lanes load the coefficients once)
    int side = 8;            // side³ beads
  };
  const Variant variants[] = {
      {contact::NormalModel::kHooke, contact::RollingModel::kNone, false, false},
      {contact::NormalModel::kHooke, contact::RollingModel::kCdt, true, false},
      {contact::NormalModel::kHertz, contact::RollingModel::kNone, false, true},
      {contact::NormalModel::kHertz, contact::RollingModel::kCdt, true, false},
      {contact::NormalModel::kHooke, contact::RollingModel::kNone, false, false, true},
      {contact::NormalModel::kHertz, contact::RollingModel::kNone, false, false, false, 7},
  };
  for (const Variant& v : variants) {
    dem::Scene scene = bidisperse_scene(false, v.side);
    scene.contact.models.normal = v.normal;
    scene.contact.models.rolling = v.rolling;
    scene.contact.hooke.limit_force = v.limit_force;
    scene.contact.hertz.limit_force = v.limit_force;
    scene.contact.torsion_torque = v.limit_force;
    if (v.keep_separated_history) {
      scene.neighbours.separated_history = dem::SeparatedHistory::kKeepUntilRebuild;
    }
    if (v.one_class) {
      for (auto& bead : scene.particles) {
        bead.radius = 0.005;
        bead.species = 0;
      }
    }
    const std::string what =
        std::string(contact::to_string(v.normal)) + " + " +
        std::string(contact::to_string(v.rolling)) +
        (v.limit_force ? ", limit_force, torsion" : "") +
        (v.keep_separated_history ? ", histories kept" : "") +
        (v.one_class ? ", one class of bead" : "") +
        (v.side != 8 ? ", " + std::to_string(v.side * v.side * v.side) + " beads" : "");
    scene.lane_forces = false;
    auto one_at_a_time = dem::make_engine(scene);
    EXPECT_FALSE(one_at_a_time->uses_lanes());
    one_at_a_time->run(3000);
    ASSERT_GT(one_at_a_time->neighbour_builds(), 3u) << what;
    ASSERT_GT(one_at_a_time->contacts().size(), 200u) << what;
    scene.lane_forces = true;
    for (int threads : {1, 2}) {
      auto lanes = dem::make_engine(scene);
      EXPECT_TRUE(lanes->uses_lanes()) << what;
      lanes->set_threads(threads);
      lanes->run(3000);
      expect_identical(*one_at_a_time, *lanes,
                       what + ", lanes on " + std::to_string(threads) + " thread(s)");
    }
  }
  // A model without a lane form (epsd2) computes one contact at a time, and still integrates
  // in lanes, with the same bits.
  EXPECT_FALSE(dem::make_engine(bidisperse_scene(false, 4))->uses_lanes());
  dem::Scene epsd2 = bidisperse_scene(false, 7);
  epsd2.lane_forces = false;
  auto scalar = dem::make_engine(epsd2);
  scalar->run(3000);
  ASSERT_GT(scalar->neighbour_builds(), 3u);
  epsd2.lane_forces = true;
  for (int threads : {1, 2}) {
    auto lanes = dem::make_engine(epsd2);
    lanes->set_threads(threads);
    lanes->run(3000);
    expect_identical(*scalar, *lanes,
                     "epsd2, integration in lanes on " + std::to_string(threads) + " thread(s)");
  }
}

// A faceted drum (radius 40 mm, 24 facets round, 2 along, 30 mm wide) with a meshed paddle across
// it and flat ends, turning at 2 turns a second about y so that the walls, not only the beads,
// run the lists out; 150 beads of 2 and 3 mm tumble inside.
dem::Scene meshed_drum_scene(bool reference) {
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

// The wall candidates (elements within R + skin/2 of a bead, binned on the cell grid) and the
// distance bound that skips most of them at each step against the oracle that queries every
// element for every bead exactly at every step: the same contacts, so the same bits, through
// rebuilds that the turning walls force.
TEST(WallCandidates, SameBitsAsQueryingEveryElementAtEveryStep) {
  auto grid = dem::make_engine(meshed_drum_scene(false));
  auto reference = dem::make_engine(meshed_drum_scene(true));
  std::size_t wall_contacts = 0;
  for (int block = 0; block < 60; ++block) {  // 0.2 s: the walls turn by 0.4 of a turn
    grid->run(100);
    reference->run(100);
    const std::string what = "t = " + std::to_string(grid->time());
    ASSERT_EQ(grid->wall_contact_count(), reference->wall_contact_count()) << what;
    wall_contacts += grid->wall_contact_count();
    const auto& p = grid->particles();
    const auto& q = reference->particles();
    ASSERT_EQ(p.id, q.id) << what;
    for (std::size_t i = 0; i < p.size(); ++i) {
      ASSERT_EQ(p.position[i], q.position[i]) << what << ", particle " << p.id[i];
      ASSERT_EQ(p.angular_velocity[i], q.angular_velocity[i]) << what << ", particle " << p.id[i];
    }
  }
  const dem::EngineState s = grid->state();
  const dem::EngineState t = reference->state();
  ASSERT_EQ(s.wall_histories.size(), t.wall_histories.size());
  for (std::size_t h = 0; h < s.wall_histories.size(); ++h) {
    ASSERT_EQ(s.wall_histories[h].values, t.wall_histories[h].values);
  }
  EXPECT_EQ(s.work_by_walls, t.work_by_walls);
  EXPECT_GT(wall_contacts, 1000u);           // the bed lies on the shell and the paddle
  EXPECT_GT(grid->neighbour_builds(), 10u);  // the lists ran out again and again
}

}  // namespace
}  // namespace verification
