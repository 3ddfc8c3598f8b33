#pragma once

#include <string>

#include "contact/cohesion_off.h"
#include "contact/kinematics.h"
#include "contact/normal_force.h"
#include "contact/pair_material.h"
#include "contact/pair_quantities.h"
#include "contact/tangential_force.h"
#include "core/inline.h"
#include "core/lane_math.h"
#include "core/vec3.h"

namespace contact {

// Forces and torques of one contact (Real = double, ContactForces) or of four in lanes. i gets
// force_i and torque_i; j gets −force_i and torque_j (a wall contact updates only i).
template <class Real>
struct ContactForcesOf {
  drumix::lanes::Vec3Of<Real> force_i = drumix::lanes::zero_of<Real>();  // Fn n + F_t [N]
  drumix::lanes::Vec3Of<Real> torque_i = drumix::lanes::zero_of<Real>();  // −c_i n × F_t − T_roll
  drumix::lanes::Vec3Of<Real> torque_j = drumix::lanes::zero_of<Real>();  // −c_j n × F_t + T_roll
  Real fn{};                                                              // normal force [N]
};
using ContactForces = ContactForcesOf<double>;

// One contact model: a normal, a tangential, a rolling and a cohesion model (the rows of
// contact/model_table.h), evaluated in LIGGGHTS' order normal → cohesion → tangential → rolling;
// later ones read Fn, kn, kt, γt. The engine's loop is a template over this struct, so everything
// inlines. Without cohesion (CohesionOff, kActs false) the code is that of the other three alone.
template <class Normal, class Tangential, class Rolling, class Cohesion = CohesionOff>
struct ContactModel {
  using NormalModelType = Normal;
  using TangentialModelType = Tangential;
  using RollingModelType = Rolling;
  using CohesionModelType = Cohesion;

  struct Params {
    typename Normal::Params normal;
    typename Tangential::Params tangential;
    typename Rolling::Params rolling;
    [[no_unique_address]] typename Cohesion::Params cohesion;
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
    Cohesion::check(params.cohesion, where);
  }

  // Everything about a contact that depends only on which two kinds of bead (or bead and wall
  // material) touch: an engine computes it once per pair of classes at setup, so that its inner
  // loop does no pow() or sqrt() for it. Each normal model says what it keeps (hooke: kn, kt, γn,
  // γt; hertz: the constants its δ-dependent coefficients come from).
  struct Coefficients {
    PairMaterial material;
    PairQuantities quantities;  // R*, m*, I_r, the radii
    typename Normal::Coefficients normal;
    [[no_unique_address]] typename Cohesion::Coefficients cohesion;
  };

  static Coefficients coefficients(const Params& params, const PairMaterial& material,
                                   const PairQuantities& pair) noexcept {
    return {material, pair, Normal::coefficients(params.normal, material, pair),
            Cohesion::coefficients(params.cohesion, material, pair)};
  }

  // The forces of one contact (Real = double: c its Coefficients, history its History) or of
  // four in lanes (lane l's Coefficients at c[l], history a LaneHistory). `dt` [s];
  // `update_history` false in a setup force pass.
  template <class Real, class C, class H>
  DRUMIX_FORMULA static ContactForcesOf<Real> forces_of(const Params& params, const C& c,
                                                        const PairKinematicsOf<Real>& k, double dt,
                                                        bool update_history, H& history) noexcept {
    const auto& material = drumix::lanes::member(c, &Coefficients::material);
    const auto& quantities = drumix::lanes::member(c, &Coefficients::quantities);
    const NormalForceOf<Real> normal =
        normal_of<Real>(params, drumix::lanes::member(c, &Coefficients::normal), k);
    ContactForcesOf<Real> f;
    if constexpr (Cohesion::kActs) {
      const Real fn_coh =
          cohesion_of<Real>(params, drumix::lanes::member(c, &Coefficients::cohesion), k);
      NormalForceOf<Real> seen = normal;
      seen.fn = Cohesion::seen_normal_force(params.cohesion, normal.fn, fn_coh);
      const TangentialForceOf<Real> tangential =
          tangential_of<Real>(params, material, seen, k, dt, update_history, history.tangential);
      const drumix::lanes::Vec3Of<Real> rolling = rolling_of<Real>(
          params, material, quantities, seen, k, dt, update_history, history.rolling);
      f.fn = normal.fn + fn_coh;
      // In LIGGGHTS' order of adding to the force: normal, cohesion, tangential.
      f.force_i = normal.fn * k.n + fn_coh * k.n + tangential.force;
      f.torque_i = tangential.torque_i - rolling;
      f.torque_j = tangential.torque_j + rolling;
    } else {
      const TangentialForceOf<Real> tangential =
          tangential_of<Real>(params, material, normal, k, dt, update_history, history.tangential);
      const drumix::lanes::Vec3Of<Real> rolling = rolling_of<Real>(
          params, material, quantities, normal, k, dt, update_history, history.rolling);
      f.fn = normal.fn;
      f.force_i = normal.fn * k.n + tangential.force;
      f.torque_i = tangential.torque_i - rolling;
      f.torque_j = tangential.torque_j + rolling;
    }
    return f;
  }

  DRUMIX_ALWAYS_INLINE static ContactForces force(const Params& params, const Coefficients& c,
                                                  const PairKinematics& k, double dt,
                                                  bool update_history, History& history) noexcept {
    return forces_of<double>(params, c, k, dt, update_history, history);
  }

  static ContactForces force(const Params& params, const PairMaterial& material,
                             const PairQuantities& pair, const PairKinematics& k, double dt,
                             bool update_history, History& history) noexcept {
    return force(params, coefficients(params, material, pair), k, dt, update_history, history);
  }

#if DRUMIX_HAVE_LANES
  // Whether the three models have a lane form (force_lanes); an engine without it computes one
  // contact at a time.
  static constexpr bool kHasLanes = requires {
    requires Normal::kHasLanes && Tangential::kHasLanes && Rolling::kHasLanes &&
        Cohesion::kHasLanes;
  };

  using LaneForces = ContactForcesOf<drumix::lanes::Real>;
  struct LaneHistory {
    typename Tangential::LaneHistory tangential;
    typename Rolling::LaneHistory rolling;
  };
  DRUMIX_LANES static LaneHistory load_lanes(History* const* h) noexcept {
    const typename Tangential::History* tangential[drumix::lanes::kWidth];
    const typename Rolling::History* rolling[drumix::lanes::kWidth];
    for (int l = 0; l < drumix::lanes::kWidth; ++l) {
      tangential[l] = &h[l]->tangential;
      rolling[l] = &h[l]->rolling;
    }
    return {Tangential::load_lanes(tangential), Rolling::load_lanes(rolling)};
  }
  // The lanes l with keep[l] into *h[l].
  DRUMIX_LANES static void store_lanes(const LaneHistory& lanes, History* const* h,
                                       const bool* keep) noexcept {
    typename Tangential::History* tangential[drumix::lanes::kWidth];
    typename Rolling::History* rolling[drumix::lanes::kWidth];
    for (int l = 0; l < drumix::lanes::kWidth; ++l) {
      tangential[l] = &h[l]->tangential;
      rolling[l] = &h[l]->rolling;
    }
    Tangential::store_lanes(lanes.tangential, tangential, keep);
    Rolling::store_lanes(lanes.rolling, rolling, keep);
  }

  // force() with update_history of four contacts (lane l: coefficients *c[l], the lanes of k and
  // history), bit for bit; `history` is updated.
  DRUMIX_LANE_MATH static LaneForces force_lanes(const Params& params, const Coefficients* const* c,
                                                 const LanePairKinematics& k, double dt,
                                                 LaneHistory& history) noexcept {
    return forces_of<drumix::lanes::Real>(params, c, k, dt, /*update_history=*/true, history);
  }
#endif

  // Each part's force through its entry point for one contact or for four lanes (the parts
  // without lanes have the first only).
  template <class Real, class N>
  DRUMIX_FORMULA static NormalForceOf<Real> normal_of(const Params& params, const N& c,
                                                      const PairKinematicsOf<Real>& k) noexcept {
    if constexpr (drumix::lanes::Number<Real>::kOneLane) {
      return Normal::force(params.normal, c, k.delta, k.v_n);
    } else {
      return Normal::force_lanes(params.normal, c.data(), k.delta, k.v_n);
    }
  }
  template <class Real, class Q>
  DRUMIX_FORMULA static Real cohesion_of(const Params& params, const Q& c,
                                         const PairKinematicsOf<Real>& k) noexcept {
    if constexpr (drumix::lanes::Number<Real>::kOneLane) {
      return Cohesion::force(params.cohesion, c, k);
    } else {
      return Cohesion::force_lanes(params.cohesion, c.data(), k);
    }
  }
  template <class Real, class M, class H>
  DRUMIX_FORMULA static TangentialForceOf<Real> tangential_of(
      const Params& params, const M& material, const NormalForceOf<Real>& normal,
      const PairKinematicsOf<Real>& k, double dt, bool update_history, H& history) noexcept {
    if constexpr (drumix::lanes::Number<Real>::kOneLane) {
      return Tangential::force(params.tangential, material, normal, k, dt, update_history, history);
    } else {
      return Tangential::force_lanes(params.tangential, material.data(), normal, k, dt, history);
    }
  }
  template <class Real, class M, class Q, class H>
  DRUMIX_FORMULA static drumix::lanes::Vec3Of<Real> rolling_of(
      const Params& params, const M& material, const Q& quantities,
      const NormalForceOf<Real>& normal, const PairKinematicsOf<Real>& k, double dt,
      bool update_history, H& history) noexcept {
    if constexpr (drumix::lanes::Number<Real>::kOneLane) {
      return Rolling::torque(params.rolling, material, quantities, normal, k, dt, update_history,
                             history);
    } else {
      return Rolling::torque_lanes(params.rolling, material.data(), quantities.data(), normal, k,
                                   dt, history);
    }
  }

  // Elastic energy stored in one contact [J]: the normal and the tangential spring's (cohesion
  // adds none).
  static double elastic_energy(const Coefficients& c, const PairKinematics& k,
                               const History& history) noexcept {
    return Normal::elastic_energy(c.normal, k.delta) +
           Tangential::elastic_energy(Normal::tangential_stiffness(c.normal, k.delta),
                                      history.tangential);
  }
};

}  // namespace contact
