// Head-on impacts (issue 3, verification 1 and 2): restitution, contact duration, peak force and
// overlap against closed forms and the worked numbers of docs/contact-models.md §10.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/normal_hooke.h"
#include "contact/pair_material.h"
#include "scene_builder.h"

namespace verification {
namespace {

constexpr double kRadius = 0.005;

struct Impact {
  double restitution = 0.0;
  double duration = 0.0;      // [s]
  double peak_force = 0.0;    // [N]
  double peak_overlap = 0.0;  // [m]
};

// Two beads approaching each other at `speed` (relative) along x, or one bead hitting the plane
// x = 0 at `speed`. Measured from the engine's own step-by-step run.
Impact run_impact(dem::Scene scene, double speed, bool against_wall, double dt) {
  scene.time_step = dt;
  const double gap = 1e-6;
  if (against_wall) {
    scene.particles = {bead({kRadius + gap, 0, 0}, kRadius, {-speed, 0, 0})};
    scene.walls = {plane_wall({0, 0, 0}, {1, 0, 0})};
  } else {
    scene.particles = {bead({-kRadius - gap, 0, 0}, kRadius, {0.5 * speed, 0, 0}),
                       bead({kRadius + gap, 0, 0}, kRadius, {-0.5 * speed, 0, 0})};
  }
  auto engine = dem::make_engine(scene);
  Impact impact;
  std::uint64_t contact_steps = 0;
  bool started = false;
  for (int s = 0; s < 10000000; ++s) {
    engine->run(1);
    const auto& p = engine->particles();
    const std::size_t i = engine->index_of(0);
    double overlap;
    if (against_wall) {
      overlap = kRadius - p.position[i].x();
    } else {
      const std::size_t j = engine->index_of(1);
      overlap = 2 * kRadius - (p.position[j] - p.position[i]).norm();
    }
    if (overlap > 0) {
      started = true;
      ++contact_steps;
      impact.peak_overlap = std::max(impact.peak_overlap, overlap);
      impact.peak_force = std::max(impact.peak_force, std::abs(p.force[i].x()));
    } else if (started) {
      break;
    }
  }
  const auto& p = engine->particles();
  const double v_after =
      against_wall ? p.velocity[engine->index_of(0)].x()
                   : p.velocity[engine->index_of(1)].x() - p.velocity[engine->index_of(0)].x();
  impact.restitution = std::abs(v_after) / speed;
  impact.duration = static_cast<double>(contact_steps) * dt;
  return impact;
}

// Closed-form hooke contact duration π/√(kn/m* − (γn/2m*)²) of the scene's pair or wall contact.
double hooke_duration(const dem::Scene& scene, bool against_wall) {
  const auto material =
      contact::make_pair_material(glass(), scene.wall_materials[0], scene.particle_pairs[0][0]);
  const double m = bead_mass(kRadius);
  const auto q = against_wall ? contact::wall_quantities(kRadius, m)
                              : contact::pair_quantities(kRadius, m, kRadius, m);
  const auto c = contact::NormalHooke::coefficients(scene.contact.params.of<contact::NormalHooke>(),
                                                    material, q);
  return contact::NormalHooke::contact_time(c.kn, c.gamma_n, q.m_eff);
}

TEST(HeadOnImpact, HookeRestitutionAndDurationOverTheRangeOfE) {
  // 0.5 % on e and on t_c; dt = 1e-7 s resolves a 1 ms contact to 1e-4.
  for (const bool wall : {false, true}) {
    for (const double e : {0.1, 0.3, 0.5, 0.67, 0.9, 0.99}) {
      const dem::Scene scene = basic_scene(e, 0.0);
      const Impact impact = run_impact(scene, 2.0, wall, 1e-7);
      EXPECT_NEAR(impact.restitution, e, 0.005 * e) << "wall " << wall << " e " << e;
      const double expected = hooke_duration(scene, wall);
      EXPECT_NEAR(impact.duration, expected, 0.005 * expected) << "wall " << wall << " e " << e;
    }
  }
}

TEST(HeadOnImpact, HertzRestitutionOverTheRangeOfE) {
  for (const bool wall : {false, true}) {
    for (const double e : {0.1, 0.3, 0.5, 0.67, 0.9, 0.99}) {
      dem::Scene scene = basic_scene(e, 0.0);
      scene.contact.models.normal = contact::NormalModel::kHertz;
      const Impact impact = run_impact(scene, 2.0, wall, 1e-7);
      EXPECT_NEAR(impact.restitution, e, 0.005 * e) << "wall " << wall << " e " << e;
    }
  }
}

TEST(HeadOnImpact, WorkedNumbersOfTheSpec) {
  // §10: hooke pp 10 mm at 2 m/s: t_c = 1.0027e-3 s, e = 0.6700, with limitForce e = 0.6920;
  // hooke pw: t_c = 1.1518e-3 s; hertz pp t_c = 9.766e-4 s, hertz pw 1.1218e-3 s.
  dem::Scene scene = basic_scene(0.67, 0.0);
  Impact pp = run_impact(scene, 2.0, false, 1e-7);
  EXPECT_NEAR(pp.duration, 1.0027e-3, 2e-7);
  EXPECT_NEAR(pp.restitution, 0.6700, 5e-4);
  EXPECT_NEAR(run_impact(scene, 2.0, true, 1e-7).duration, 1.1518e-3, 2e-7);
  scene.contact.params.of<contact::NormalHooke>().limit_force = true;
  EXPECT_NEAR(run_impact(scene, 2.0, false, 1e-7).restitution, 0.6920, 5e-4);
  scene.contact.params.of<contact::NormalHooke>().limit_force = false;
  scene.contact.models.normal = contact::NormalModel::kHertz;
  EXPECT_NEAR(run_impact(scene, 2.0, false, 1e-7).duration, 9.766e-4, 2e-7);
  EXPECT_NEAR(run_impact(scene, 2.0, true, 1e-7).duration, 1.1218e-3, 2e-7);
}

TEST(HeadOnImpact, ElasticHertzMatchesHertzTheory) {
  // e = 1: δ_max = (15 m* v² / (16 Y* √R*))^(2/5), F_max = (4/3) Y* √R* δ_max^(3/2),
  // t_c = 2.9432 δ_max / v (Hertz 1882; Johnson, Contact Mechanics §11.4). 1 %.
  for (const bool wall : {false, true}) {
    dem::Scene scene = basic_scene(1.0, 0.0);
    scene.contact.models.normal = contact::NormalModel::kHertz;
    const double v = 1.0;
    const Impact impact = run_impact(scene, v, wall, 1e-7);
    const double m = bead_mass(kRadius);
    const double m_eff = wall ? m : m / 2;
    const double r_eff = wall ? kRadius : kRadius / 2;
    const double y_eff = contact::effective_youngs_modulus(glass(), glass());
    const double delta_max =
        std::pow(15.0 * m_eff * v * v / (16.0 * y_eff * std::sqrt(r_eff)), 0.4);
    const double f_max = 4.0 / 3.0 * y_eff * std::sqrt(r_eff) * std::pow(delta_max, 1.5);
    EXPECT_NEAR(impact.peak_overlap, delta_max, 0.01 * delta_max) << "wall " << wall;
    EXPECT_NEAR(impact.peak_force, f_max, 0.01 * f_max) << "wall " << wall;
    EXPECT_NEAR(impact.duration, 2.9432 * delta_max / v, 0.01 * 2.9432 * delta_max / v);
    EXPECT_NEAR(impact.restitution, 1.0, 1e-3);
  }
}

}  // namespace
}  // namespace verification
