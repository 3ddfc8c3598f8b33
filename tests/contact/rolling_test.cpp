#include <gtest/gtest.h>

#include <cmath>

#include "contact/contact_model.h"
#include "contact/kinematics.h"
#include "contact/normal_hooke.h"
#include "contact/rolling_cdt.h"
#include "contact/rolling_epsd.h"
#include "contact/rolling_epsd2.h"
#include "contact/rolling_none.h"
#include "contact/tangential_history.h"
#include "core/error.h"
#include "spec_values.h"

namespace contact {
namespace {

using drumix::Vec3;
using spec::kRelTol;

constexpr double kDt = 1e-5;
constexpr double kDelta = 1e-4;

// §10 rolling set-up: hooke pp, δ = 1e-4 (v_n = 0), μ_r = 0.1, n = x̂, ω_i = (3,4,0), ω_j = 0.
struct RollingCase {
  PairMaterial material = spec::pair_material(0.5, 0.1, 0.3);
  PairQuantities pair = spec::pp();
  NormalForce normal;
  PairKinematics k;

  RollingCase() {
    NormalHooke::Params params;
    params.characteristic_velocity = spec::kCharacteristicVelocity;
    normal = NormalHooke::force(params, material, pair, kDelta, 0.0);
    k.n = Vec3::UnitX();
    k.delta = kDelta;
    k.c_i = lever_arm(spec::kRadius, kDelta);
    k.c_j = k.c_i;
    k.omega_r = Vec3(3.0, 4.0, 0.0);
  }
};

TEST(RollingCdt, SpecTorqueAsCoded) {
  const RollingCase c;
  EXPECT_REL(c.material.rolling_friction * c.normal.kn * kDelta * c.pair.r_eff, 1.762909e-4,
             kRelTol);
  RollingCdt::History h;
  const Vec3 t = RollingCdt::torque({}, c.material, c.pair, c.normal, c.k, kDt, true, h);
  EXPECT_NEAR(t.x(), 0.0, 1e-18);
  EXPECT_REL(t.y(), 1.410327e-4, kRelTol);  // the doc's unit vector would give 1.762909e-4
  EXPECT_NEAR(t.z(), 0.0, 1e-18);
}

TEST(RollingCdt, TorsionTorqueKeepsFullDirection) {
  const RollingCase c;
  RollingCdt::Params params;
  params.torsion_torque = true;
  RollingCdt::History h;
  const Vec3 t = RollingCdt::torque(params, c.material, c.pair, c.normal, c.k, kDt, true, h);
  EXPECT_REL(t.norm(), 1.762909e-4, kRelTol);
  EXPECT_REL(t.x(), 0.6 * 1.762909e-4, kRelTol);
}

TEST(RollingCdt, UsesElasticForceOnlyAndZeroWithoutRotation) {
  RollingCase c;
  c.normal.fn = 123.0;  // damping must not enter
  RollingCdt::History h;
  Vec3 t = RollingCdt::torque({}, c.material, c.pair, c.normal, c.k, kDt, true, h);
  EXPECT_REL(t.y(), 1.410327e-4, kRelTol);
  c.k.omega_r = Vec3::Zero();
  t = RollingCdt::torque({}, c.material, c.pair, c.normal, c.k, kDt, true, h);
  EXPECT_EQ(t, Vec3::Zero());
}

TEST(RollingEpsd2, SpecStepAndSaturationAfterExactly100Steps) {
  const RollingCase c;
  const double k_r = c.normal.kt * c.pair.r_eff * c.pair.r_eff;
  EXPECT_REL(k_r, 4.407273e-2, kRelTol);
  const double step = 1.762909e-6;
  const double limit = 1.762909e-4;
  RollingEpsd2::History h;
  Vec3 t = RollingEpsd2::torque({}, c.material, c.pair, c.normal, c.k, kDt, true, h);
  EXPECT_REL(t.y(), step, kRelTol);
  EXPECT_NEAR(t.x(), 0.0, 1e-20);  // torsion removed
  EXPECT_EQ(h.torque, t);
  for (int n = 2; n <= 99; ++n) {
    t = RollingEpsd2::torque({}, c.material, c.pair, c.normal, c.k, kDt, true, h);
    ASSERT_REL(t.y(), n * step, kRelTol) << "step " << n;
    ASSERT_LT(t.norm(), limit * (1.0 - 1e-3)) << "saturated early at step " << n;
  }
  t = RollingEpsd2::torque({}, c.material, c.pair, c.normal, c.k, kDt, true, h);
  EXPECT_REL(t.norm(), limit, kRelTol);  // step 100 reaches the limit
  for (int n = 101; n <= 110; ++n) {
    t = RollingEpsd2::torque({}, c.material, c.pair, c.normal, c.k, kDt, true, h);
    ASSERT_REL(t.norm(), limit, kRelTol) << "step " << n;  // and stays there
    ASSERT_REL(h.torque.norm(), limit, kRelTol) << "step " << n;
  }
}

TEST(RollingEpsd2, SetupPassDoesNotStore) {
  const RollingCase c;
  RollingEpsd2::History h;
  const Vec3 t = RollingEpsd2::torque({}, c.material, c.pair, c.normal, c.k, kDt, false, h);
  EXPECT_REL(t.y(), 1.762909e-6, kRelTol);
  EXPECT_EQ(h.torque, Vec3::Zero());
}

TEST(RollingEpsd, SpecFirstStep) {
  const RollingCase c;
  const double k_r = RollingEpsd::stiffness(c.normal.kn, 0.1, c.pair.r_eff);
  EXPECT_REL(k_r, 9.916364e-4, kRelTol);
  EXPECT_REL(c.pair.rolling_inertia, 2.474004e-8, kRelTol);
  EXPECT_REL(RollingEpsd::damping(0.3, c.pair.rolling_inertia, k_r), 2.971856e-6, kRelTol);
  RollingEpsd::History h;
  const Vec3 t = RollingEpsd::torque({}, c.material, c.pair, c.normal, c.k, kDt, true, h);
  EXPECT_REL(t.y(), 1.192709e-5, kRelTol);
  EXPECT_NEAR(t.x(), 0.0, 1e-20);
  EXPECT_REL(h.torque.y(), k_r * 4.0 * kDt, 1e-12);  // stored without the dashpot
}

TEST(RollingEpsd, SaturatedHasNoDamping) {
  const RollingCase c;
  const double limit = 1.762909e-4;
  RollingEpsd::History h;
  h.torque = Vec3(0.0, limit, 0.0);
  const Vec3 t = RollingEpsd::torque({}, c.material, c.pair, c.normal, c.k, kDt, true, h);
  EXPECT_REL(t.norm(), limit, kRelTol);
  EXPECT_EQ(t, h.torque);
}

TEST(RollingNone, NoTorque) {
  const RollingCase c;
  RollingNone::History h;
  EXPECT_EQ(RollingNone::torque({}, c.material, c.pair, c.normal, c.k, kDt, true, h), Vec3::Zero());
}

TEST(ContactModel, ComposesNormalTangentialRolling) {
  using Model = ContactModel<NormalHooke, TangentialHistory, RollingEpsd2>;
  RollingCase c;
  c.k.v_tr = Vec3(0.0, 0.1, 0.0);
  c.k.v_n = -0.5;
  Model::Params params;
  params.normal.characteristic_velocity = spec::kCharacteristicVelocity;
  EXPECT_NO_THROW(Model::check(params));
  Model::History h{};
  const ContactForces f = Model::force(params, c.material, c.pair, c.k, kDt, true, h);
  const NormalForce normal = NormalHooke::force(params.normal, c.material, c.pair, kDelta, -0.5);
  EXPECT_REL(f.fn, 0.987482, kRelTol);
  TangentialHistory::History th;
  const TangentialForce tf = TangentialHistory::force({}, c.material, normal, c.k, kDt, true, th);
  RollingEpsd2::History rh;
  const Vec3 roll = RollingEpsd2::torque({}, c.material, c.pair, normal, c.k, kDt, true, rh);
  EXPECT_EQ(f.force_i, normal.fn * c.k.n + tf.force);
  EXPECT_EQ(f.torque_i, tf.torque_i - roll);  // i receives −T
  EXPECT_EQ(f.torque_j, tf.torque_j + roll);  // j receives +T
  EXPECT_EQ(h.tangential.xi, th.xi);
  EXPECT_EQ(h.rolling.torque, rh.torque);
  params.normal.characteristic_velocity = 0.0;
  EXPECT_THROW(Model::check(params), drumix::Error);
}

}  // namespace
}  // namespace contact
