#pragma once

#include <cmath>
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

// LIGGGHTS rolling_friction epsd2 (src/rolling_model_epsd2.h), elastic-plastic spring, SI units.
//   ω_t = ω_r − (ω_r·n) n  (the full ω_r with torsion_torque)   [rad/s]
//   k_r = kt R*²  (kt of the normal model: hooke kn, hertz 8G*√(R*δ))   [N m/rad]
//   M' = M + k_r ω_t dt; if |M'| > μ_r |Fn| R* (Fn with damping), M' is scaled to that size [N m]
//   if update_history: M ← M'.  T = M' (no dashpot).
// The stored M is never projected or rotated when n changes. i receives −T, j receives +T.
struct RollingEpsd2 {
  static constexpr std::string_view kName = "epsd2";  // its LIGGGHTS name
  // Its spring torque lives in the contact history, which LIGGGHTS keeps only with tangential
  // history.
  static constexpr bool kNeedsTangentialHistory = true;
  struct Params {
    bool torsion_torque = false;  // use the full ω_r
  };
  static constexpr std::tuple kParamKeys{ParamKey{"torsion_torque", &Params::torsion_torque}};

  // Spring torque M [N m], zero when the contact is created.
  struct History {
    drumix::Vec3 torque = drumix::Vec3::Zero();
  };

  static void check(const Params&, const std::string& = "") {}

  DRUMIX_ALWAYS_INLINE static drumix::Vec3 torque(const Params& params,
                                                  const PairMaterial& material,
                                                  const PairQuantities& pair,
                                                  const NormalForce& normal,
                                                  const PairKinematics& k, double dt,
                                                  bool update_history, History& history) noexcept {
    const drumix::Vec3 omega_t =
        params.torsion_torque ? k.omega_r : drumix::Vec3(k.omega_r - k.omega_r.dot(k.n) * k.n);
    const double k_r = normal.kt * pair.r_eff * pair.r_eff;
    drumix::Vec3 m = history.torque + (k_r * dt) * omega_t;
    const double limit = material.rolling_friction * std::abs(normal.fn) * pair.r_eff;
    const double magnitude = m.norm();
    if (magnitude > limit) m *= limit / magnitude;
    if (update_history) history.torque = m;
    return m;
  }
};

}  // namespace contact
