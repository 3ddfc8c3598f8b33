// Head-on collisions integrated the way LIGGGHTS steps (velocity Verlet, spec §5), checked against
// §10's table and the hooke closed form. Physics tolerance: 0.5 % on e and t_c.
#include <gtest/gtest.h>

#include <optional>

#include "contact/contact_model.h"
#include "contact/kinematics.h"
#include "contact/normal_hertz.h"
#include "contact/normal_hooke.h"
#include "contact/rolling_none.h"
#include "contact/tangential_history.h"
#include "spec_values.h"

namespace contact {
namespace {

using drumix::Vec3;

constexpr double kDt = 1e-7;
constexpr double kApproachSpeed = 2.0;
constexpr double kPhysicsTol = 5e-3;

struct Collision {
  double restitution = 0.0;   // separation speed / approach speed
  double contact_time = 0.0;  // steps with δ > 0, times dt [s]
};

// Two equal 10 mm beads approaching at 2 m/s along x (or one bead hitting the plane x = 0 at 2 m/s
// when `wall`), starting 1 µm from contact, with μ = 0.5 (no effect head-on).
template <class Normal>
Collision collide(const typename Normal::Params& normal_params, bool wall) {
  using Model = ContactModel<Normal, TangentialHistory, RollingNone>;
  typename Model::Params params;
  params.normal = normal_params;
  Model::check(params);
  const PairMaterial material = spec::pair_material(0.5);
  const double m = spec::mass();
  const double r = spec::kRadius;
  const double gap = 1e-6;
  const PairQuantities pair = wall ? wall_quantities(r, m) : pair_quantities(r, m, r, m);

  ParticleState i{{r + (wall ? gap : 0.5 * gap), 0.0, 0.0}, {0.0, 0.0, 0.0}, Vec3::Zero(), r};
  ParticleState j{{-i.position.x(), 0.0, 0.0}, {0.0, 0.0, 0.0}, Vec3::Zero(), r};
  if (wall) {
    i.velocity.x() = -kApproachSpeed;
  } else {
    i.velocity.x() = -0.5 * kApproachSpeed;
    j.velocity.x() = 0.5 * kApproachSpeed;
  }
  typename Model::History history{};
  Vec3 f_i = Vec3::Zero();
  Vec3 f_j = Vec3::Zero();
  bool touched = false;
  long contact_steps = 0;
  for (long step = 0; step < 1000000; ++step) {
    i.velocity += 0.5 * kDt / m * f_i;
    j.velocity += 0.5 * kDt / m * f_j;
    i.position += kDt * i.velocity;
    if (!wall) j.position += kDt * j.velocity;
    const std::optional<PairKinematics> k =
        wall ? wall_kinematics(i, Vec3::Zero(), Vec3::Zero()) : pair_kinematics(i, j);
    f_i.setZero();
    f_j.setZero();
    if (k) {
      touched = true;
      ++contact_steps;
      const ContactForces f = Model::force(params, material, pair, *k, kDt, true, history);
      f_i = f.force_i;
      f_j = -f.force_i;
    } else if (touched) {
      break;
    }
    i.velocity += 0.5 * kDt / m * f_i;
    j.velocity += 0.5 * kDt / m * f_j;
  }
  EXPECT_TRUE(touched);
  const double separation = wall ? i.velocity.x() : i.velocity.x() - j.velocity.x();
  return {separation / kApproachSpeed, contact_steps * kDt};
}

NormalHooke::Params hooke(bool limit_force) {
  NormalHooke::Params params;
  params.characteristic_velocity = spec::kCharacteristicVelocity;
  params.limit_force = limit_force;
  return params;
}

NormalHertz::Params hertz(bool limit_force) {
  NormalHertz::Params params;
  params.limit_force = limit_force;
  return params;
}

TEST(Collision, HookePair) {
  const Collision c = collide<NormalHooke>(hooke(false), false);
  const PairQuantities pp = spec::pp();
  const NormalForce coeffs = NormalHooke::coefficients(hooke(false), spec::pair_material(), pp);
  const double closed_form = NormalHooke::contact_time(coeffs.kn, coeffs.gamma_n, pp.m_eff);
  EXPECT_REL(c.restitution, 0.67, kPhysicsTol);
  EXPECT_REL(c.contact_time, closed_form, kPhysicsTol);
  EXPECT_REL(c.contact_time, 1.0027e-3, kPhysicsTol);
}

TEST(Collision, HookePairLimitForce) {
  const Collision c = collide<NormalHooke>(hooke(true), false);
  EXPECT_REL(c.restitution, 0.692, kPhysicsTol);
  EXPECT_REL(c.contact_time, 1.0019e-3, kPhysicsTol);
}

TEST(Collision, HertzPair) {
  const Collision c = collide<NormalHertz>(hertz(false), false);
  EXPECT_REL(c.restitution, 0.67, kPhysicsTol);
  EXPECT_REL(c.contact_time, 9.766e-4, kPhysicsTol);
}

TEST(Collision, HertzPairLimitForce) {
  const Collision c = collide<NormalHertz>(hertz(true), false);
  EXPECT_REL(c.restitution, 0.692, kPhysicsTol);
  EXPECT_REL(c.contact_time, 9.751e-4, kPhysicsTol);
}

TEST(Collision, HookeWall) {
  const Collision c = collide<NormalHooke>(hooke(false), true);
  EXPECT_REL(c.restitution, 0.67, kPhysicsTol);
  EXPECT_REL(c.contact_time, 1.1518e-3, kPhysicsTol);
  const Collision limited = collide<NormalHooke>(hooke(true), true);
  EXPECT_REL(limited.restitution, 0.692, kPhysicsTol);
  EXPECT_REL(limited.contact_time, 1.1508e-3, kPhysicsTol);
}

TEST(Collision, HertzWall) {
  const Collision c = collide<NormalHertz>(hertz(false), true);
  EXPECT_REL(c.restitution, 0.67, kPhysicsTol);
  EXPECT_REL(c.contact_time, 1.1218e-3, kPhysicsTol);
  const Collision limited = collide<NormalHertz>(hertz(true), true);
  EXPECT_REL(limited.restitution, 0.692, kPhysicsTol);
  EXPECT_REL(limited.contact_time, 1.1201e-3, kPhysicsTol);
}

}  // namespace
}  // namespace contact
