#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

#include "contact/kinematics.h"
#include "contact/normal_force.h"
#include "contact/pair_material.h"
#include "contact/tangential_force.h"
#include "core/inline.h"

namespace contact {

// LIGGGHTS tangential_model no_history (src/tangential_model_no_history.h), SI units: a pure
// dashpot capped by Coulomb,
//   F_t = −min(μ|Fn|, γt |v_tr|) v_tr/|v_tr|   [N]  (0 when v_tr = 0),
// with torques −c_i n × F_t on i and −c_j n × F_t on j. No history, no spring.
struct TangentialNoHistory {
  static constexpr std::string_view kName = "no_history";  // its LIGGGHTS name
  struct Params {};
  struct History {};

  static void check(const Params&, const std::string& = "") {}

  // No spring, no stored energy.
  static double elastic_energy(double, const History&) noexcept { return 0.0; }

  DRUMIX_ALWAYS_INLINE static TangentialForce force(const Params&, const PairMaterial& material,
                                                    const NormalForce& normal,
                                                    const PairKinematics& k, double, bool,
                                                    History&) noexcept {
    TangentialForce f;
    const double slip = k.v_tr.norm();
    if (slip != 0.0) {
      const double coulomb = material.friction * std::abs(normal.fn);
      const double damping = normal.gamma_t * slip;
      f.force = -(std::min(coulomb, damping) / slip) * k.v_tr;
    }
    add_tangential_torques(k.n, k.c_i, k.c_j, f);
    return f;
  }
};

}  // namespace contact
