#pragma once

#include <numbers>
#include <string>
#include <string_view>
#include <tuple>

#include "contact/kinematics.h"
#include "contact/pair_material.h"
#include "contact/pair_quantities.h"
#include "contact/param_key.h"
#include "core/inline.h"
#include "core/lane_math.h"

namespace contact {

// LIGGGHTS cohesion sjkr, simplified JKR (src/cohesion_model_sjkr.h and doc/gran_cohesion_sjkr.txt
// of LIGGGHTS-PUBLIC 3.8.0), SI units. While two surfaces overlap (δ > 0; nothing acts once they
// part) it adds an attractive normal force
//   F_coh = −k A                                                            [N] along n on i,
// with k the cohesion energy density of the pair of types (cohesionEnergyDensity, J/m³, >= 0)
// and A the contact area [m²]:
//   pair: A = −(π/4) (r − R_i − R_j)(r + R_i − R_j)(r − R_i + R_j)(r + R_i + R_j) / r²,
//         r = R_i + R_j − δ the centre distance: the disc where the two sphere surfaces cut;
//   wall: A = π (R_i² − r²), r = R_i − δ the centre's distance from the wall (a sphere of infinite
//         radius; LIGGGHTS' area_ratio, 1 for every wall in 3.8.0, is left out).
// i gets F_coh n and j −F_coh n. The force is added after the normal model's and before the
// tangential model runs; with tangential_reduce off (LIGGGHTS' default) the tangential and
// rolling models see the normal model's Fn alone, so cohesion does not raise the Coulomb limit;
// with it on they see Fn + F_coh. limit_force clamps the normal model's Fn only.
struct CohesionSjkr {
  static constexpr std::string_view kName = "sjkr";
  static constexpr bool kActs = true;

  struct Params {
    bool tangential_reduce = false;  // the tangential and rolling models see Fn + F_coh
  };
  static constexpr std::tuple kParamKeys{ParamKey{"tangential_reduce", &Params::tangential_reduce}};

  static void check(const Params&, const std::string& = "") {}

  struct Coefficients {
    double energy_density = 0.0;  // k [J/m³]
    double radius_i = 0.0;        // R_i [m]
    double radius_j = 0.0;        // R_j [m], unused for a wall
    bool wall = false;
  };

  static Coefficients coefficients(const Params&, const PairMaterial& material,
                                   const PairQuantities& pair) noexcept {
    return {material.cohesion_energy_density, pair.radius_i, pair.radius_j, pair.wall};
  }

  // −π/4, as LIGGGHTS' `- M_PI/4` (negation and division by 4 are exact).
  static constexpr double kMinusQuarterPi = -std::numbers::pi / 4.0;

  // A [m²] of a pair of spheres of radii R_i, R_j [m] at overlap δ [m], of one contact
  // (Real = double) or of four in lanes. In contact (0 < δ <= (R_i + R_j)/2) r = (R_i + R_j) − δ
  // is the very centre distance the engine took δ from, bit for bit (both subtractions are exact).
  template <class Real>
  DRUMIX_FORMULA static Real pair_area(Real ri, Real rj, Real delta) noexcept {
    const Real r = ri + rj - delta;
    return drumix::lanes::splat_to<Real>(kMinusQuarterPi) *
           ((r - ri - rj) * (r + ri - rj) * (r - ri + rj) * (r + ri + rj)) / (r * r);
  }

  // A [m²] at overlap δ [m] (a wall: a sphere of infinite radius).
  DRUMIX_ALWAYS_INLINE static double contact_area(const Coefficients& c, double delta) noexcept {
    const double ri = c.radius_i;
    if (c.wall) {
      const double r = ri - delta;
      return (ri * ri - r * r) * std::numbers::pi;
    }
    return pair_area(ri, c.radius_j, delta);
  }

  // F_coh [N] along n on i (<= 0: attractive) from k [J/m³] and A [m²].
  template <class Real>
  DRUMIX_FORMULA static Real force_of(Real energy_density, Real area) noexcept {
    return -energy_density * area;
  }

  DRUMIX_ALWAYS_INLINE static double force(const Params&, const Coefficients& c,
                                           const PairKinematics& k) noexcept {
    return force_of(c.energy_density, contact_area(c, k.delta));
  }

  // The normal force the tangential and rolling models see [N], of one contact or of four.
  template <class Real>
  DRUMIX_FORMULA static Real seen_normal_force(const Params& params, Real fn,
                                               Real fn_coh) noexcept {
    return params.tangential_reduce ? Real(fn + fn_coh) : fn;
  }

#if DRUMIX_HAVE_LANES
  // force() of four pair contacts (lane l with coefficients *c[l], never a wall: the engine's
  // lanes compute pairs only).
  static constexpr bool kHasLanes = true;
  DRUMIX_LANE_MATH static drumix::lanes::Real force_lanes(const Params&,
                                                          const Coefficients* const* c,
                                                          const LanePairKinematics& k) noexcept {
    using drumix::lanes::gather;
    return force_of(
        gather(c, &Coefficients::energy_density),
        pair_area(gather(c, &Coefficients::radius_i), gather(c, &Coefficients::radius_j), k.delta));
  }
#endif
};

}  // namespace contact
