#pragma once

#include <cmath>
#include <string>

#include "contact/kinematics.h"
#include "contact/normal_force.h"
#include "contact/pair_material.h"
#include "contact/tangential_force.h"
#include "core/inline.h"
#include "core/vec3.h"

namespace contact {

// LIGGGHTS tangential_model history (src/tangential_model_history.h), SI units. Per step, with
// kt and γt from the normal model and μ the coefficient of friction:
//   1. if update_history: ξ ← ξ + v_tr dt, then ξ ← ξ − (ξ·n) n (a projection, not a rotation:
//      |ξ| shrinks by cos θ when n tilts by θ)                                   [m]
//   2. spring force F_e = −kt ξ                                                  [N]
//   3. Coulomb limit F_C = μ |Fn| (Fn with its damping term, so friction acts while Fn < 0) [N]
//   4. sliding, kt|ξ| > F_C: F_t = F_e F_C/(kt|ξ|), no damping; if update_history ξ ← −F_t/kt,
//      so |ξ| = μ|Fn|/kt (ξ becomes 0 when Fn = 0, as with limit_force)
//   5. sticking: F_t = F_e − γt v_tr (its magnitude may exceed μ|Fn|: the test ignores damping)
//   6. torques −c_i n × F_t on i and −c_j n × F_t on j.
// With hertz, kt = 8G*√(R*δ) at the current δ: a total-displacement model, not incremental Mindlin.
struct TangentialHistory {
  struct Params {};

  // Elastic tangential displacement ξ [m], zero when the contact is created.
  struct History {
    drumix::Vec3 xi = drumix::Vec3::Zero();
  };

  static void check(const Params&, const std::string& = "") {}

  // Elastic energy of the tangential spring [J]: kt |ξ|² / 2.
  static double elastic_energy(double kt, const History& history) noexcept {
    return 0.5 * kt * history.xi.squaredNorm();
  }

  // `dt` [s]; `update_history` is false during a setup force pass (history read, not changed).
  DRUMIX_ALWAYS_INLINE static TangentialForce force(const Params&, const PairMaterial& material,
                                                    const NormalForce& normal,
                                                    const PairKinematics& k, double dt,
                                                    bool update_history,
                                                    History& history) noexcept {
    drumix::Vec3& xi = history.xi;
    if (update_history) {
      xi += k.v_tr * dt;
      xi -= xi.dot(k.n) * k.n;
    }
    TangentialForce f;
    const drumix::Vec3 spring = -normal.kt * xi;
    const double coulomb = material.friction * std::abs(normal.fn);
    // kt|ξ| > F_C tested on squares: the square root is needed only when sliding.
    const double spring_sq = spring.squaredNorm();
    if (spring_sq > coulomb * coulomb) {
      // spring_sq > 0 here, so the ratio is finite; it is 0 when the Coulomb limit is 0.
      f.force = spring * (coulomb / std::sqrt(spring_sq));
      if (update_history) xi = -f.force / normal.kt;
    } else {
      f.force = spring - normal.gamma_t * k.v_tr;
    }
    add_tangential_torques(k.n, k.c_i, k.c_j, f);
    return f;
  }
};

}  // namespace contact
