// A bead on a plane (issue 3, verification 4, 5 and 7): sliding into rolling, rolling friction,
// the resting overlap.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/normal_hooke.h"
#include "scene_builder.h"

namespace verification {
namespace {

constexpr double kRadius = 0.005;
constexpr double kG = 9.81;

double resting_overlap(const dem::Scene& scene) {
  const double m = bead_mass(kRadius);
  const auto material = contact::make_pair_material(glass(), glass(), scene.wall_pairs[0][0]);
  const auto c = contact::NormalHooke::coefficients(scene.contact.params.of<contact::NormalHooke>(),
                                                    material, contact::wall_quantities(kRadius, m));
  return m * kG / c.kn;
}

// A bead resting on z = 0 under gravity, launched along x with v0 and no spin.
std::unique_ptr<dem::Engine> launched_bead(dem::Scene scene, double v0) {
  scene.gravity = Vec3(0, 0, -kG);
  scene.particles = {bead({0, 0, kRadius - resting_overlap(scene)}, kRadius, {v0, 0, 0})};
  scene.walls = {plane_wall({0, 0, 0}, {0, 0, 1})};
  return dem::make_engine(scene);
}

double slip(const dem::Engine& engine) {
  const auto& p = engine.particles();
  return p.velocity[0].x() - kRadius * p.angular_velocity[0].y();
}

TEST(BeadOnPlane, RestsAtTheOverlapOfItsWeight) {
  dem::Scene scene = basic_scene(0.67, 0.5);
  scene.time_step = 1e-6;
  scene.gravity = Vec3(0, 0, -kG);
  scene.particles = {bead({0, 0, kRadius}, kRadius)};
  scene.walls = {plane_wall({0, 0, 0}, {0, 0, 1})};
  auto engine = dem::make_engine(scene);
  engine->run(200000);  // 0.2 s: 170 contact times, the oscillation is long damped
  const double overlap = kRadius - engine->particles().position[0].z();
  const double expected = resting_overlap(scene);
  EXPECT_NEAR(overlap, expected, 0.005 * expected);
  EXPECT_LT(std::abs(engine->particles().velocity[0].z()), 1e-6);
}

TEST(BeadOnPlane, SlidingBeadEndsRollingAtFiveSevenths) {
  const double v0 = 0.5;
  const double mu = 0.5;
  dem::Scene scene = basic_scene(0.67, mu);
  scene.time_step = 1e-6;
  auto engine = launched_bead(scene, v0);
  const double expected_time = 2.0 * v0 / (7.0 * mu * kG);
  double rolling_since = -1.0;
  while (engine->time() < 3 * expected_time) {
    engine->run(1);
    if (rolling_since < 0 && std::abs(slip(*engine)) < 1e-3 * v0) rolling_since = engine->time();
  }
  EXPECT_NEAR(rolling_since, expected_time, 0.02 * expected_time);
  EXPECT_NEAR(engine->particles().velocity[0].x(), 5.0 / 7.0 * v0, 0.005 * 5.0 / 7.0 * v0);
}

TEST(BeadOnPlane, CdtRollingFrictionDeceleratesAtFiveSeventhsMuRG) {
  const double mu_r = 0.02;
  dem::Scene scene = basic_scene(0.67, 0.5, mu_r);
  scene.contact.models.rolling = contact::RollingModel::kCdt;
  scene.time_step = 1e-6;
  auto engine = launched_bead(scene, 0.5);
  engine->run(50000);  // rolling from t ≈ 0.03 s
  const double t0 = engine->time();
  const double v0 = engine->particles().velocity[0].x();
  engine->run(100000);
  const double deceleration = (v0 - engine->particles().velocity[0].x()) / (engine->time() - t0);
  const double expected = 5.0 / 7.0 * mu_r * kG;
  EXPECT_NEAR(deceleration, expected, 0.02 * expected);
}

TEST(BeadOnPlane, Epsd2BringsTheBeadToRest) {
  dem::Scene scene = basic_scene(0.67, 0.5, 0.05);
  scene.contact.models.rolling = contact::RollingModel::kEpsd2;
  scene.time_step = 1e-5;
  auto engine = launched_bead(scene, 0.1);
  engine->run(60000);  // 0.6 s; (5/7) μ_r g brings 0.071 m/s to rest in 0.2 s
  EXPECT_LT(std::abs(engine->particles().velocity[0].x()), 1e-4);
  EXPECT_LT(std::abs(engine->particles().angular_velocity[0].y()), 1e-4 / kRadius);
}

TEST(BeadOnPlane, NoRollingFrictionKeepsItRolling) {
  dem::Scene scene = basic_scene(0.67, 0.5, 0.0);
  scene.time_step = 1e-5;
  auto engine = launched_bead(scene, 0.1);
  engine->run(10000);
  const double v = engine->particles().velocity[0].x();
  EXPECT_NEAR(v, 5.0 / 7.0 * 0.1, 0.005 * 5.0 / 7.0 * 0.1);
  engine->run(50000);
  EXPECT_NEAR(engine->particles().velocity[0].x(), v, 1e-3 * v);
}

}  // namespace
}  // namespace verification
