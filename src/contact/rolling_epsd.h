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

// LIGGGHTS rolling_friction epsd (src/rolling_model_epsd.h), elastic-plastic spring with a
// dashpot, SI units.
//   ω_t = ω_r − (ω_r·n) n  (the full ω_r with torsion_torque)   [rad/s]
//   k_r = 2.25 kn μ_r² R*²   [N m/rad]
//   M' = M + k_r ω_t dt; if |M'| > μ_r |Fn| R* (Fn with damping), M' is scaled to that size [N m]
//   if update_history: M ← M' (the spring torque, without damping)
//   not saturated: T = M' + C_r ω_t, C_r = η_r 2 √(I_r k_r) [N m s/rad], I_r from PairQuantities
//   saturated:     T = M' (no damping).
// i receives −T, j receives +T.
struct RollingEpsd {
  static constexpr std::string_view kName = "epsd";  // its LIGGGHTS name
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

  // k_r [N m/rad] from kn [N/m], μ_r and R* [m].
  static double stiffness(double kn, double rolling_friction, double r_eff) noexcept {
    return 2.25 * kn * rolling_friction * rolling_friction * r_eff * r_eff;
  }

  // C_r [N m s/rad] from η_r, I_r [kg m²] and k_r [N m/rad].
  static double damping(double rolling_viscous_damping, double rolling_inertia,
                        double k_r) noexcept {
    return rolling_viscous_damping * 2.0 * std::sqrt(rolling_inertia * k_r);
  }

  DRUMIX_ALWAYS_INLINE static drumix::Vec3 torque(const Params& params,
                                                  const PairMaterial& material,
                                                  const PairQuantities& pair,
                                                  const NormalForce& normal,
                                                  const PairKinematics& k, double dt,
                                                  bool update_history, History& history) noexcept {
    const drumix::Vec3 omega_t =
        params.torsion_torque ? k.omega_r : drumix::Vec3(k.omega_r - k.omega_r.dot(k.n) * k.n);
    const double k_r = stiffness(normal.kn, material.rolling_friction, pair.r_eff);
    drumix::Vec3 m = history.torque + (k_r * dt) * omega_t;
    const double limit = material.rolling_friction * std::abs(normal.fn) * pair.r_eff;
    const double magnitude = m.norm();
    const bool saturated = magnitude > limit;
    if (saturated) m *= limit / magnitude;
    if (update_history) history.torque = m;
    if (saturated) return m;
    return m + damping(material.rolling_viscous_damping, pair.rolling_inertia, k_r) * omega_t;
  }
};

}  // namespace contact
