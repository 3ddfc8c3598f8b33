// Cohesion sjkr (spec §11): the contact area and force of LIGGGHTS 3.8.0's simplified JKR for
// pairs and walls against the worked numbers, the area against the geometry of two spheres, and
// how a ContactModel adds the force (along n, outside the Coulomb limit unless tangential_reduce).
#include "contact/cohesion_sjkr.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "contact/contact_model.h"
#include "contact/normal_hertz.h"
#include "contact/rolling_none.h"
#include "contact/tangential_history.h"
#include "spec_values.h"

namespace contact {
namespace {

using drumix::Vec3;
using spec::kRadius;
using spec::kRelTol;
using spec::kSmallRadius;

constexpr double kEnergyDensity = 1e5;  // [J/m³]
constexpr double kOverlap = 1e-4;       // [m]

CohesionSjkr::Coefficients coefficients(const PairQuantities& pair,
                                        double energy_density = kEnergyDensity) {
  PairMaterial material;
  material.cohesion_energy_density = energy_density;
  return CohesionSjkr::coefficients({}, material, pair);
}

PairKinematics at_overlap(double delta) {
  PairKinematics k;
  k.delta = delta;
  return k;
}

TEST(CohesionSjkr, WorkedNumbersOfPairsAndWall) {
  // §11's table, k = 1e5 J/m³, δ = 1e-4 m.
  const auto pp = coefficients(spec::pp());
  const auto pp_small =
      coefficients(pair_quantities(kRadius, spec::mass(), kSmallRadius, spec::small_mass()));
  const auto pw = coefficients(spec::pw());
  EXPECT_REL(CohesionSjkr::contact_area(pp, kOverlap), 1.562942e-6, kRelTol);
  EXPECT_REL(CohesionSjkr::force({}, pp, at_overlap(kOverlap)), -0.1562942, kRelTol);
  EXPECT_REL(CohesionSjkr::contact_area(pp_small, kOverlap), 1.036678e-6, kRelTol);
  EXPECT_REL(CohesionSjkr::force({}, pp_small, at_overlap(kOverlap)), -0.1036678, kRelTol);
  EXPECT_REL(CohesionSjkr::contact_area(pw, kOverlap), 3.110177e-6, kRelTol);
  EXPECT_REL(CohesionSjkr::force({}, pw, at_overlap(kOverlap)), -0.3110177, kRelTol);
  // Small overlaps: A → 2π R* δ (pair R* = R/2, wall R* = R), so a wall pulls twice as hard.
  const double tiny = 1e-7;
  EXPECT_REL(CohesionSjkr::contact_area(pp, tiny), 2.0 * std::numbers::pi * kRadius / 2 * tiny,
             1e-4);
  EXPECT_REL(CohesionSjkr::contact_area(pw, tiny), 2.0 * std::numbers::pi * kRadius * tiny, 1e-4);
}

TEST(CohesionSjkr, AreaIsTheDiscWhereTheTwoSphereSurfacesCut) {
  // Spheres R_i, R_j at centre distance r cut in a circle at x = (r² + R_i² − R_j²)/(2r) from i's
  // centre, of radius² R_i² − x²: A = π (R_i² − x²), computed another way.
  for (const auto& [ri, rj, delta] :
       {std::tuple{5e-3, 5e-3, 1e-4}, std::tuple{5e-3, 2.5e-3, 3e-4},
        std::tuple{2.5e-3, 5e-3, 1e-6}, std::tuple{1e-3, 4e-3, 5e-4}}) {
    const double r = ri + rj - delta;
    const double x = (r * r + ri * ri - rj * rj) / (2.0 * r);
    const double expected = std::numbers::pi * (ri * ri - x * x);
    const auto c = coefficients(pair_quantities(ri, 1.0, rj, 1.0));
    EXPECT_REL(CohesionSjkr::contact_area(c, delta), expected, 1e-9) << ri << " " << rj;
  }
  // A wall is the limit of a sphere of infinite radius.
  const auto wall = coefficients(wall_quantities(kRadius, 1.0));
  const auto huge = coefficients(pair_quantities(kRadius, 1.0, 1e4, 1.0));
  EXPECT_REL(CohesionSjkr::contact_area(huge, kOverlap), CohesionSjkr::contact_area(wall, kOverlap),
             1e-6);
}

TEST(CohesionSjkr, AttractiveAndProportionalToTheEnergyDensity) {
  const auto none = coefficients(spec::pp(), 0.0);
  EXPECT_EQ(CohesionSjkr::force({}, none, at_overlap(kOverlap)), 0.0);
  const double once = CohesionSjkr::force({}, coefficients(spec::pp()), at_overlap(kOverlap));
  const double twice =
      CohesionSjkr::force({}, coefficients(spec::pp(), 2 * kEnergyDensity), at_overlap(kOverlap));
  EXPECT_LT(once, 0.0);
  EXPECT_DOUBLE_EQ(twice, 2.0 * once);
}

using Cohesive = ContactModel<NormalHertz, TangentialHistory, RollingNone, CohesionSjkr>;
using Plain = ContactModel<NormalHertz, TangentialHistory, RollingNone>;

// Hertz pp at δ = 1e-4, n = x̂, sliding along ŷ (a spring far beyond the Coulomb limit).
struct Sliding {
  PairKinematics k;
  Sliding() {
    k.n = Vec3::UnitX();
    k.delta = kOverlap;
    k.v_n = 0.0;
    k.v_tr = Vec3(0.0, 0.1, 0.0);
    k.c_i = k.c_j = kRadius - kOverlap / 2;
  }
};

TEST(CohesionSjkr, AddedAlongTheNormalOutsideTheCoulombLimitByDefault) {
  PairMaterial material = spec::pair_material(0.5);
  material.cohesion_energy_density = kEnergyDensity;
  const Sliding s;
  Cohesive::Params params;
  Cohesive::History h_cohesive;
  Plain::History h_plain;
  h_cohesive.tangential.xi = h_plain.tangential.xi = Vec3(0.0, 1e-3, 0.0);
  const auto cohesive = Cohesive::force(params, material, spec::pp(), s.k, 1e-5, true, h_cohesive);
  const auto plain = Plain::force({}, material, spec::pp(), s.k, 1e-5, true, h_plain);
  const double fn = 0.350287;        // hertz Fn(δ = 1e-4, v_n = 0), §10
  const double fn_coh = -0.1562942;  // §11
  EXPECT_REL(plain.fn, fn, kRelTol);
  EXPECT_REL(cohesive.fn, fn + fn_coh, kRelTol);
  EXPECT_REL(cohesive.force_i.x(), fn + fn_coh, kRelTol);
  // tangential_reduce off: the friction sees the normal model's Fn alone, bit for bit.
  EXPECT_EQ(cohesive.force_i.y(), plain.force_i.y());
  EXPECT_REL(std::abs(cohesive.force_i.y()), 0.5 * fn, kRelTol);
  EXPECT_EQ(h_cohesive.tangential.xi, h_plain.tangential.xi);
  // On, it sees Fn + F_coh.
  params.cohesion.tangential_reduce = true;
  Cohesive::History h_reduced;
  h_reduced.tangential.xi = Vec3(0.0, 1e-3, 0.0);
  const auto reduced = Cohesive::force(params, material, spec::pp(), s.k, 1e-5, true, h_reduced);
  EXPECT_REL(std::abs(reduced.force_i.y()), 0.5 * (fn + fn_coh), kRelTol);
  EXPECT_EQ(reduced.force_i.x(), cohesive.force_i.x());
}

TEST(CohesionSjkr, LimitForceClampsTheNormalModelOnly) {
  PairMaterial material = spec::pair_material(0.5);
  material.cohesion_energy_density = kEnergyDensity;
  Sliding s;
  s.k.v_n = 5.0;  // separating fast: the damped Hertz force is attractive, clamped to 0
  Cohesive::Params params;
  params.normal.limit_force = true;
  Cohesive::History h;
  const auto f = Cohesive::force(params, material, spec::pp(), s.k, 1e-5, true, h);
  EXPECT_REL(f.fn, -0.1562942, kRelTol);
  EXPECT_REL(f.force_i.x(), -0.1562942, kRelTol);
}

}  // namespace
}  // namespace contact
