#pragma once

#include <cmath>
#include <string>
#include <string_view>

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
  static constexpr std::string_view kName = "history";  // its LIGGGHTS name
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

  // The force of one contact (Real = double, material a PairMaterial, history a History) or of
  // four in lanes (lane l's material at material[l], history a LaneHistory). `dt` [s];
  // `update_history` is false during a setup force pass (history read, not changed).
  template <class Real, class M, class K, class H>
  DRUMIX_FORMULA static TangentialForceOf<Real> force_of(const M& material,
                                                         const NormalForceOf<Real>& normal,
                                                         const K& k, double dt, bool update_history,
                                                         H& history) noexcept {
    namespace lanes = drumix::lanes;
    using Vec = lanes::Vec3Of<Real>;
    Vec& xi = history.xi;
    if (update_history) {
      xi = xi + k.v_tr * lanes::splat_to<Real>(dt);
      xi = xi - lanes::dot(xi, k.n) * k.n;
    }
    TangentialForceOf<Real> f;
    const Vec spring = -normal.kt * xi;
    const Real coulomb = lanes::gather(material, &PairMaterial::friction) * lanes::abs(normal.fn);
    // kt|ξ| > F_C tested on squares: the square root is needed only when sliding.
    const Real spring_sq = lanes::squared_norm(spring);
    const auto sliding = spring_sq > coulomb * coulomb;
    if (lanes::any(sliding)) {
      // spring_sq > 0 where sliding, so the ratio is finite there (0 when the Coulomb limit is 0);
      // the sticking lanes may divide 0 by 0, and the selects drop them.
      const Vec limited = spring * (coulomb / lanes::sqrt(spring_sq));
      f.force = lanes::select(sliding, limited, Vec(spring - normal.gamma_t * k.v_tr));
      if (update_history) xi = lanes::select(sliding, Vec(-limited / normal.kt), xi);
    } else {
      f.force = spring - normal.gamma_t * k.v_tr;
    }
    add_tangential_torques(k.n, k.c_i, k.c_j, f);
    return f;
  }

  DRUMIX_ALWAYS_INLINE static TangentialForce force(const Params&, const PairMaterial& material,
                                                    const NormalForce& normal,
                                                    const PairKinematics& k, double dt,
                                                    bool update_history,
                                                    History& history) noexcept {
    return force_of(material, normal, k, dt, update_history, history);
  }

#if DRUMIX_HAVE_LANES
  // force() of four contacts with update_history, bit for bit; lane l of `history` is that
  // contact's ξ, updated in place (the caller stores the lanes it keeps).
  static constexpr bool kHasLanes = true;
  struct LaneHistory {
    drumix::lanes::Vec3 xi;
  };
  DRUMIX_LANES static LaneHistory load_lanes(const History* const* h) noexcept {
    const double* p[drumix::lanes::kWidth];
    for (int l = 0; l < drumix::lanes::kWidth; ++l) p[l] = h[l]->xi.data();
    return {drumix::lanes::gather_vec3(p)};
  }
  // The lanes l with keep[l] into *h[l].
  DRUMIX_LANES static void store_lanes(const LaneHistory& lanes, History* const* h,
                                       const bool* keep) noexcept {
    const drumix::lanes::Rows rows = drumix::lanes::transpose(lanes.xi);
    for (int l = 0; l < drumix::lanes::kWidth; ++l) {
      if (keep[l]) drumix::lanes::store_xyz(h[l]->xi.data(), rows.row[l]);
    }
  }

  DRUMIX_LANE_MATH static LaneTangentialForce force_lanes(const Params&,
                                                          const PairMaterial* const* material,
                                                          const LaneNormalForce& normal,
                                                          const LanePairKinematics& k, double dt,
                                                          LaneHistory& history) noexcept {
    return force_of(material, normal, k, dt, /*update_history=*/true, history);
  }
#endif
};

}  // namespace contact
