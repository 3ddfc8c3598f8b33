#pragma once

#include <string>

#include "contact/kinematics.h"
#include "contact/normal_force.h"
#include "contact/pair_material.h"
#include "contact/pair_quantities.h"
#include "contact/tangential_force.h"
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

  // `dt` [s]; `update_history` false in a setup force pass. No allocation, no exceptions.
  static ContactForces force(const Params& params, const PairMaterial& material,
                             const PairQuantities& pair, const PairKinematics& k, double dt,
                             bool update_history, History& history) noexcept {
    const NormalForce normal = Normal::force(params.normal, material, pair, k.delta, k.v_n);
    const TangentialForce tangential = Tangential::force(params.tangential, material, normal, k, dt,
                                                         update_history, history.tangential);
    const drumix::Vec3 rolling = Rolling::torque(params.rolling, material, pair, normal, k, dt,
                                                 update_history, history.rolling);
    ContactForces f;
    f.fn = normal.fn;
    f.force_i = normal.fn * k.n + tangential.force;
    f.torque_i = tangential.torque_i - rolling;
    f.torque_j = tangential.torque_j + rolling;
    return f;
  }
};

}  // namespace contact
