#pragma once

#include <cmath>
#include <string>
#include <string_view>
#include <tuple>

#include "contact/normal_force.h"
#include "contact/pair_material.h"
#include "contact/pair_quantities.h"
#include "contact/param_key.h"
#include "core/inline.h"

namespace contact {

// LIGGGHTS normal_model hertz (src/normal_model_hertz.h; the EDEM/Tsuji form), SI units. All
// coefficients are recomputed every step from the current overlap δ > 0 [m], with s = √(R* δ):
//   Sn = 2 Y* s                      [N/m]   (dFn/dδ of the elastic force)
//   St = 8 G* s                      [N/m]
//   kn = (4/3) Y* s                  [N/m]
//   kt = St                          [N/m]
//   γn = −2 √(5/6) β √(Sn m*)        [N s/m], β = ln e / √((ln e)² + π²) <= 0
//   γt = −2 √(5/6) β √(St m*)        [N s/m], 0 without tangential_damping
//   Fn = kn δ − γn v_n = (4/3) Y* √R* δ^(3/2) − γn v_n   [N]; max(Fn, 0) with limit_force.
// There is no √(5/3) factor anywhere. Precondition δ > 0 (LIGGGHTS stops on δ < 0).
struct NormalHertz {
  static constexpr std::string_view kName = "hertz";  // its LIGGGHTS name
  struct Params {
    bool tangential_damping = true;  // γt as above, else 0
    bool limit_force = false;        // Fn = max(Fn, 0)
  };
  static constexpr std::tuple kParamKeys{
      ParamKey{"tangential_damping", &Params::tangential_damping},
      ParamKey{"limit_force", &Params::limit_force}};

  // Nothing to check; kept so that every normal model has the same setup interface.
  static void check(const Params&, const std::string& = "") {}

  // Sn = 2 Y* √(R* δ) [N/m].
  static double normal_stiffness(double youngs_modulus, double r_eff, double delta) noexcept {
    return 2.0 * youngs_modulus * std::sqrt(r_eff * delta);
  }

  // St = kt = 8 G* √(R* δ) [N/m].
  static double tangential_stiffness(double shear_modulus, double r_eff, double delta) noexcept {
    return 8.0 * shear_modulus * std::sqrt(r_eff * delta);
  }

  // The contact duration that bounds the time step (dem::ContactTables): the elastic Hertz
  // estimate at impact speed v [m/s], 2.868 (m*² / (R* Y*² v))^(1/5) [s] (spec §10).
  static double contact_time(const Params&, const PairMaterial& material,
                             const PairQuantities& pair, double impact_velocity) noexcept {
    const double m = pair.m_eff;
    const double y = material.youngs_modulus;
    return 2.868 * std::pow(m * m / (pair.r_eff * y * y * impact_velocity), 0.2);
  }

  // What the pair alone decides (ContactModel::Coefficients): every coefficient depends on δ,
  // so these are the material's and the pair's constants they are computed from.
  struct Coefficients {
    double youngs_modulus = 0.0;  // Y* [Pa]
    double shear_modulus = 0.0;   // G* [Pa]
    double beta = 0.0;            // ln e / √((ln e)² + π²)
    double r_eff = 0.0;           // R* [m]
    double m_eff = 0.0;           // m* [kg]
  };

  static Coefficients coefficients(const Params&, const PairMaterial& material,
                                   const PairQuantities& pair) noexcept {
    return {material.youngs_modulus, material.shear_modulus, material.beta, pair.r_eff, pair.m_eff};
  }

  // The force of one contact (Real = double, c a Coefficients) or of four in lanes (c the four
  // lanes' Coefficients, lane l's at c[l]).
  template <class Real, class C>
  DRUMIX_FORMULA static NormalForceOf<Real> force_of(const Params& params, const C& c, Real delta,
                                                     Real v_n) noexcept {
    using drumix::lanes::gather;
    // 2√(5/6)
    constexpr double kDampingFactor = 1.8257418583505538;
    const Real youngs_modulus = gather(c, &Coefficients::youngs_modulus);
    const Real beta = gather(c, &Coefficients::beta);
    const Real m_eff = gather(c, &Coefficients::m_eff);
    const Real s = drumix::lanes::sqrt(gather(c, &Coefficients::r_eff) * delta);
    const Real sn = 2.0 * youngs_modulus * s;
    const Real st = 8.0 * gather(c, &Coefficients::shear_modulus) * s;
    NormalForceOf<Real> f;
    f.kn = 4.0 / 3.0 * youngs_modulus * s;
    f.kt = st;
    f.gamma_n = -kDampingFactor * beta * drumix::lanes::sqrt(sn * m_eff);
    f.gamma_t = params.tangential_damping
                    ? Real(-kDampingFactor * beta * drumix::lanes::sqrt(st * m_eff))
                    : drumix::lanes::splat_to<Real>(0.0);
    set_normal_force(f, delta, v_n, params.limit_force);
    return f;
  }

  DRUMIX_ALWAYS_INLINE static NormalForce force(const Params& params, const Coefficients& c,
                                                double delta, double v_n) noexcept {
    return force_of(params, c, delta, v_n);
  }

  DRUMIX_ALWAYS_INLINE static NormalForce force(const Params& params, const PairMaterial& material,
                                                const PairQuantities& pair, double delta,
                                                double v_n) noexcept {
    return force(params, coefficients(params, material, pair), delta, v_n);
  }

#if DRUMIX_HAVE_LANES
  static constexpr bool kHasLanes = true;
  DRUMIX_LANE_MATH static LaneNormalForce force_lanes(const Params& params,
                                                      const Coefficients* const* c,
                                                      drumix::lanes::Real delta,
                                                      drumix::lanes::Real v_n) noexcept {
    return force_of(params, c, delta, v_n);
  }
#endif

  // Elastic energy at overlap δ [J]: ∫ (4/3) Y* √R* δ^1.5 dδ = (2/5) kn(δ) δ².
  static double elastic_energy(const Coefficients& c, double delta) noexcept {
    const double kn = 4.0 / 3.0 * c.youngs_modulus * std::sqrt(c.r_eff * delta);
    return 0.4 * kn * delta * delta;
  }

  // kt = 8 G* √(R* δ) [N/m] at overlap δ.
  static double tangential_stiffness(const Coefficients& c, double delta) noexcept {
    return 8.0 * c.shear_modulus * std::sqrt(c.r_eff * delta);
  }
};

}  // namespace contact
