#include <gtest/gtest.h>

#include <cmath>

#include "contact/kinematics.h"
#include "contact/normal_hertz.h"
#include "contact/normal_hooke.h"
#include "contact/tangential_history.h"
#include "contact/tangential_no_history.h"
#include "spec_values.h"

namespace contact {
namespace {

using drumix::Vec3;
using spec::kRelTol;

constexpr double kDt = 1e-5;
constexpr double kDelta = 1e-4;

// §10 tangential set-up: hooke pp, δ = 1e-4, v_n = 0, μ = 0.5, n = x̂, v_tr = 0.1 ŷ m/s.
struct TangentialCase {
  PairMaterial material = spec::pair_material(0.5);
  NormalForce normal;
  PairKinematics k;

  TangentialCase() {
    NormalHooke::Params params;
    params.characteristic_velocity = spec::kCharacteristicVelocity;
    normal = NormalHooke::force(params, material, spec::pp(), kDelta, 0.0);
    k.n = Vec3::UnitX();
    k.delta = kDelta;
    k.v_n = 0.0;
    k.v_tr = Vec3(0.0, 0.1, 0.0);
    k.c_i = lever_arm(spec::kRadius, kDelta);
    k.c_j = k.c_i;
  }
};

TEST(TangentialHistory, CoulombLimit) {
  const TangentialCase c;
  EXPECT_REL(c.material.friction * std::abs(c.normal.fn), 0.352582, kRelTol);
}

TEST(TangentialHistory, SpecStick) {
  const TangentialCase c;
  TangentialHistory::History h;
  const TangentialForce f = TangentialHistory::force({}, c.material, c.normal, c.k, kDt, true, h);
  EXPECT_REL(h.xi.y(), 1e-6, kRelTol);
  EXPECT_EQ(h.xi.x(), 0.0);
  EXPECT_REL(f.force.y(), -0.0635153, kRelTol);
  EXPECT_REL(-c.normal.kt * h.xi.y(), -7.05164e-3, kRelTol);  // the spring part
  EXPECT_EQ(f.force.x(), 0.0);
  EXPECT_EQ(f.force.z(), 0.0);
}

TEST(TangentialHistory, SpecSlide) {
  const TangentialCase c;
  TangentialHistory::History h;
  h.xi = Vec3(0.0, 1e-4, 0.0);
  // The values the spec lists on the way.
  const double xi = 1e-4 + 0.1 * kDt;
  EXPECT_REL(xi, 1.01e-4, 1e-12);
  EXPECT_REL(c.normal.kt * xi, 0.712215, kRelTol);
  EXPECT_REL(0.352582 / (c.normal.kt * xi), 0.495050, kRelTol);
  const TangentialForce f = TangentialHistory::force({}, c.material, c.normal, c.k, kDt, true, h);
  EXPECT_REL(f.force.y(), -0.352582, kRelTol);  // exactly the Coulomb limit: no damping
  EXPECT_REL(h.xi.y(), 5.0e-5, kRelTol);
  EXPECT_REL(c.k.c_i, 4.95e-3, 1e-12);
  EXPECT_REL(f.torque_i.z(), 1.74528e-3, kRelTol);
  EXPECT_NEAR(f.torque_i.x(), 0.0, 1e-18);
  EXPECT_NEAR(f.torque_i.y(), 0.0, 1e-18);
  EXPECT_REL(f.torque_j.z(), 1.74528e-3, kRelTol);  // −c_j n × F_t, equal arms
}

TEST(TangentialHistory, SpecProjection) {
  const TangentialCase c;
  TangentialHistory::History h;
  h.xi = Vec3(0.0, 1e-6, 0.0);
  PairKinematics tilted = c.k;
  tilted.n = Vec3(std::cos(0.01), std::sin(0.01), 0.0);
  tilted.v_tr = Vec3::Zero();
  TangentialHistory::force({}, c.material, c.normal, tilted, kDt, true, h);
  EXPECT_REL(h.xi.norm(), 9.9995e-7, kRelTol);
  EXPECT_NEAR(h.xi.dot(tilted.n), 0.0, 1e-20);
}

TEST(TangentialHistory, SetupPassLeavesHistory) {
  const TangentialCase c;
  TangentialHistory::History h;
  h.xi = Vec3(0.0, 1e-4, 0.0);  // would slide
  const TangentialForce f = TangentialHistory::force({}, c.material, c.normal, c.k, kDt, false, h);
  EXPECT_EQ(h.xi, Vec3(0.0, 1e-4, 0.0));  // neither incremented nor rescaled
  EXPECT_REL(f.force.y(), -0.352582, kRelTol);
  h.xi = Vec3(0.0, 1e-6, 0.0);  // sticks: spring on the old ξ, plus damping
  const TangentialForce g = TangentialHistory::force({}, c.material, c.normal, c.k, kDt, false, h);
  EXPECT_EQ(h.xi, Vec3(0.0, 1e-6, 0.0));
  EXPECT_REL(g.force.y(), -0.0635153, kRelTol);
}

TEST(TangentialHistory, ZeroNormalForceResetsHistory) {
  TangentialCase c;
  c.normal.fn = 0.0;  // e.g. clamped by limit_force
  TangentialHistory::History h;
  h.xi = Vec3(0.0, 1e-4, 0.0);
  const TangentialForce f = TangentialHistory::force({}, c.material, c.normal, c.k, kDt, true, h);
  EXPECT_EQ(h.xi, Vec3::Zero());
  EXPECT_EQ(f.force, Vec3::Zero());
}

TEST(TangentialHistory, AttractiveNormalForceStillGivesFriction) {
  TangentialCase c;
  c.normal.fn = -0.2;
  TangentialHistory::History h;
  h.xi = Vec3(0.0, 1e-4, 0.0);
  const TangentialForce f = TangentialHistory::force({}, c.material, c.normal, c.k, kDt, true, h);
  EXPECT_REL(f.force.norm(), 0.1, 1e-12);  // μ |Fn|
}

TEST(TangentialHistory, HertzUsesCurrentStiffness) {
  const PairMaterial material = spec::pair_material(0.5);
  const NormalForce normal = NormalHertz::force({}, material, spec::pp(), kDelta, 0.0);
  TangentialCase c;
  TangentialHistory::History h;
  const TangentialForce f = TangentialHistory::force({}, material, normal, c.k, kDt, true, h);
  EXPECT_REL(f.force.y(), -4.60490e3 * 1e-6 - 0.416528 * 0.1, kRelTol);
}

TEST(TangentialNoHistory, DashpotCappedByCoulomb) {
  TangentialCase c;
  TangentialNoHistory::History h;
  TangentialForce f = TangentialNoHistory::force({}, c.material, c.normal, c.k, kDt, true, h);
  EXPECT_REL(f.force.y(), -0.0564637, kRelTol);  // γt |v_tr| < μ|Fn|
  c.k.v_tr = Vec3(0.0, 0.0, 10.0);
  f = TangentialNoHistory::force({}, c.material, c.normal, c.k, kDt, true, h);
  EXPECT_REL(f.force.z(), -0.352582, kRelTol);               // capped
  EXPECT_REL(f.torque_i.y(), -4.95e-3 * 0.352582, kRelTol);  // −c_i x̂ × (−F ẑ) = −c_i F ŷ
  c.k.v_tr = Vec3::Zero();
  f = TangentialNoHistory::force({}, c.material, c.normal, c.k, kDt, true, h);
  EXPECT_EQ(f.force, Vec3::Zero());
}

}  // namespace
}  // namespace contact
