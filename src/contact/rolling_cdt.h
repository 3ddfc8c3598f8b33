#pragma once

#include <string>
#include <string_view>
#include <tuple>

#include "contact/kinematics.h"
#include "contact/normal_force.h"
#include "contact/pair_material.h"
#include "contact/pair_quantities.h"
#include "contact/param_key.h"
#include "core/inline.h"
#include "core/vec3.h"

namespace contact {

// LIGGGHTS rolling_friction cdt (src/rolling_model_cdt.h), constant directional torque, SI units,
// no history. With ω_r from the kinematics (pair ω_i − ω_j, wall (c_i/r) ω_i) and μ_r:
//   T = μ_r (kn δ) R* ω_r/|ω_r|   [N m]   (0 when ω_r = 0)
//   then, unless torsion_torque: T ← T − (T·n) n.
// kn δ is the elastic normal force only, without damping (hertz: (4/3) Y* √R* δ^1.5).
// As coded, T is normalised by the full |ω_r| before the projection, so |T| = μ_r kn δ R*
// |ω_r,t|/|ω_r|; the LIGGGHTS doc describes the unit vector of the projected ω_r instead.
// Particle i receives −T, j receives +T.
struct RollingCdt {
  static constexpr std::string_view kName = "cdt";  // its LIGGGHTS name
  struct Params {
    bool torsion_torque = false;  // keep the component of T along n
  };
  static constexpr std::tuple kParamKeys{ParamKey{"torsion_torque", &Params::torsion_torque}};
  struct History {};

  static void check(const Params&, const std::string& = "") {}

  // The torque of one contact (Real = double, material and pair the contact's) or of four in
  // lanes (lane l's at material[l] and pair[l]).
  template <class Real, class M, class P, class K>
  DRUMIX_FORMULA static drumix::lanes::Vec3Of<Real> torque_of(const Params& params,
                                                              const M& material, const P& pair,
                                                              const NormalForceOf<Real>& normal,
                                                              const K& k) noexcept {
    namespace lanes = drumix::lanes;
    using Vec = lanes::Vec3Of<Real>;
    const Real omega_magnitude = lanes::sqrt(lanes::squared_norm(k.omega_r));
    // Without relative rotation the torque is zero (and the division below is by zero).
    const auto still = omega_magnitude == 0.0;
    if (lanes::all(still)) return lanes::zero_of<Real>();
    const Real scale = lanes::gather(material, &PairMaterial::rolling_friction) * normal.kn *
                       k.delta * lanes::gather(pair, &PairQuantities::r_eff) / omega_magnitude;
    Vec t = scale * k.omega_r;
    if (!params.torsion_torque) t = t - lanes::dot(t, k.n) * k.n;
    return lanes::select(still, lanes::zero_of<Real>(), t);
  }

  DRUMIX_ALWAYS_INLINE static drumix::Vec3 torque(
      const Params& params, const PairMaterial& material, const PairQuantities& pair,
      const NormalForce& normal, const PairKinematics& k, double, bool, History&) noexcept {
    return torque_of(params, material, pair, normal, k);
  }

#if DRUMIX_HAVE_LANES
  static constexpr bool kHasLanes = true;
  struct LaneHistory {};
  DRUMIX_LANES static LaneHistory load_lanes(const History* const*) noexcept { return {}; }
  DRUMIX_LANES static void store_lanes(const LaneHistory&, History* const*, const bool*) noexcept {}
  DRUMIX_LANE_MATH static drumix::lanes::Vec3 torque_lanes(
      const Params& params, const PairMaterial* const* material, const PairQuantities* const* pair,
      const LaneNormalForce& normal, const LanePairKinematics& k, double, LaneHistory&) noexcept {
    return torque_of(params, material, pair, normal, k);
  }
#endif
};

}  // namespace contact
