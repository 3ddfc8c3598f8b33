#pragma once

#include <string>

#include "contact/kinematics.h"
#include "contact/normal_force.h"
#include "contact/pair_material.h"
#include "contact/pair_quantities.h"
#include "contact/tangential_force.h"
#include "core/inline.h"
#include "core/vec3.h"

namespace contact {

// Forces and torques of one contact. i gets force_i and torque_i; j gets −force_i and torque_j
// (a wall contact updates only i).
struct ContactForces {
  drumix::Vec3 force_i = drumix::Vec3::Zero();   // Fn n + F_t [N]
  drumix::Vec3 torque_i = drumix::Vec3::Zero();  // −c_i n × F_t − T_roll [N m]
  drumix::Vec3 torque_j = drumix::Vec3::Zero();  // −c_j n × F_t + T_roll [N m]
  double fn = 0.0;                               // scalar normal force [N]
};

// One contact model: a normal (NormalHooke, NormalHertz), a tangential (TangentialHistory,
// TangentialNoHistory) and a rolling model (RollingNone, RollingCdt, RollingEpsd2, RollingEpsd),
// evaluated in LIGGGHTS' order normal → tangential → rolling; later ones read Fn, kn, kt, γt.
// The engine's loop is a template over this struct, so everything inlines.
template <class Normal, class Tangential, class Rolling>
struct ContactModel {
  using NormalModelType = Normal;
  using TangentialModelType = Tangential;
  using RollingModelType = Rolling;

  struct Params {
    typename Normal::Params normal;
    typename Tangential::Params tangential;
    typename Rolling::Params rolling;
  };

  // Per-contact state, zero (value-initialised) when the contact is created.
  struct History {
    [[no_unique_address]] typename Tangential::History tangential;
    [[no_unique_address]] typename Rolling::History rolling;
  };

  // Setup-time check of all parameters; throws drumix::Error.
  static void check(const Params& params, const std::string& where = "") {
    Normal::check(params.normal, where);
    Tangential::check(params.tangential, where);
    Rolling::check(params.rolling, where);
  }

  // Everything about a contact that depends only on which two kinds of bead (or bead and wall
  // material) touch: an engine computes it once per pair of classes at setup, so that its inner
  // loop does no pow() or sqrt() for it. Each normal model says what it keeps (hooke: kn, kt, γn,
  // γt; hertz: the constants its δ-dependent coefficients come from).
  struct Coefficients {
    PairMaterial material;
    PairQuantities quantities;  // R*, m*, I_r
    typename Normal::Coefficients normal;
  };

  static Coefficients coefficients(const Params& params, const PairMaterial& material,
                                   const PairQuantities& pair) noexcept {
    return {material, pair, Normal::coefficients(params.normal, material, pair)};
  }

  // `dt` [s]; `update_history` false in a setup force pass. No allocation, no exceptions.
  DRUMIX_ALWAYS_INLINE static ContactForces force(const Params& params, const Coefficients& c,
                                                  const PairKinematics& k, double dt,
                                                  bool update_history, History& history) noexcept {
    const NormalForce normal = Normal::force(params.normal, c.normal, k.delta, k.v_n);
    const TangentialForce tangential = Tangential::force(params.tangential, c.material, normal, k,
                                                         dt, update_history, history.tangential);
    const drumix::Vec3 rolling = Rolling::torque(params.rolling, c.material, c.quantities, normal,
                                                 k, dt, update_history, history.rolling);
    ContactForces f;
    f.fn = normal.fn;
    f.force_i = normal.fn * k.n + tangential.force;
    f.torque_i = tangential.torque_i - rolling;
    f.torque_j = tangential.torque_j + rolling;
    return f;
  }

  static ContactForces force(const Params& params, const PairMaterial& material,
                             const PairQuantities& pair, const PairKinematics& k, double dt,
                             bool update_history, History& history) noexcept {
    return force(params, coefficients(params, material, pair), k, dt, update_history, history);
  }

  // Elastic energy stored in one contact [J]: the normal and the tangential spring's.
  static double elastic_energy(const Coefficients& c, const PairKinematics& k,
                               const History& history) noexcept {
    return Normal::elastic_energy(c.normal, k.delta) +
           Tangential::elastic_energy(Normal::tangential_stiffness(c.normal, k.delta),
                                      history.tangential);
  }
};

}  // namespace contact
