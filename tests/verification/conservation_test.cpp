// Conservation (issue 3, verification 6) and a pile coming to rest (verification 7).
#include <gtest/gtest.h>

#include <cmath>

#include "core/random.h"
#include "scene_builder.h"

namespace verification {
namespace {

constexpr double kRadius = 0.005;

// `n` beads on a jittered lattice inside the box [0, size]^3 with random velocities.
std::vector<dem::ParticleInit> gas(int per_side, double size, double speed, std::uint64_t seed) {
  drumix::Random random(seed);
  std::vector<dem::ParticleInit> beads;
  const double spacing = size / per_side;
  for (int i = 0; i < per_side; ++i)
    for (int j = 0; j < per_side; ++j)
      for (int k = 0; k < per_side; ++k) {
        const Vec3 x = spacing * Vec3(i + 0.5, j + 0.5, k + 0.5) +
                       Vec3(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1)) *
                           (0.4 * spacing - kRadius);
        const Vec3 v = speed * Vec3(random.normal(), random.normal(), random.normal());
        beads.push_back(bead(x, kRadius, v));
      }
  return beads;
}

TEST(Conservation, ElasticFrictionlessGasInABoxKeepsItsEnergy) {
  // e = 1, μ = 0: no dissipation at all; velocity Verlet keeps the total within 1e-4 over
  // 10^5 steps (1000 beads, gravity on).
  dem::Scene scene = basic_scene(1.0, 0.0);
  scene.gravity = Vec3(0, 0, -9.81);
  const double size = 0.2;
  scene.particles = gas(10, size, 0.5, 7);
  add_box_walls(scene, size);
  scene.time_step = 1e-5;
  auto engine = dem::make_engine(scene);
  const double e0 = engine->energy().total();
  double worst = 0.0;
  for (int block = 0; block < 100; ++block) {
    engine->run(1000);
    worst = std::max(worst, std::abs(engine->energy().total() - e0) / e0);
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(engine->neighbour_builds(), 10u);  // the gas moved: lists were rebuilt
  EXPECT_NEAR(engine->energy().dissipated / e0, 0.0, 1e-4);
}

TEST(Conservation, MomentumWithoutWallsAndGravity) {
  dem::Scene scene = basic_scene(0.5, 0.5);
  scene.particles = gas(8, 0.1, 1.0, 8);
  scene.time_step = 2e-5;
  auto engine = dem::make_engine(scene);
  const auto momentum = [&] {
    Vec3 sum = Vec3::Zero();
    const auto& p = engine->particles();
    for (std::size_t i = 0; i < p.size(); ++i) sum += p.mass[i] * p.velocity[i];
    return sum;
  };
  const Vec3 p0 = momentum();
  double scale = 0.0;
  for (std::size_t i = 0; i < engine->particles().size(); ++i) {
    scale += engine->particles().mass[i] * engine->particles().velocity[i].norm();
  }
  engine->run(20000);
  EXPECT_FALSE(engine->contacts().empty() && engine->energy().dissipated == 0.0);
  EXPECT_LT((momentum() - p0).norm(), 1e-12 * scale);
  EXPECT_GT(engine->energy().dissipated, 0.0);  // the collisions were inelastic
}

TEST(Settling, RandomPileInABoxComesToRest) {
  dem::Scene scene = basic_scene(0.67, 0.5);
  scene.gravity = Vec3(0, 0, -9.81);
  const double size = 0.08;
  scene.particles = gas(6, size, 0.2, 9);
  add_box_walls(scene, size);
  auto engine = dem::make_engine(scene);  // Rayleigh time step
  while (engine->time() < 1.5) engine->run(1000);
  const double mass = 216 * bead_mass(kRadius);
  // Below 1e-6 of the pile's potential energy scale m g d: at rest.
  EXPECT_LT(engine->energy().translational, 1e-6 * mass * 9.81 * 2 * kRadius);
  EXPECT_GT(engine->contacts().size(), 300u);
  for (const auto& x : engine->particles().position) {
    EXPECT_GT(x.z(), 0.0);
    EXPECT_LT(x.z(), size);
  }
}

}  // namespace
}  // namespace verification
