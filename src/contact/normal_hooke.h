#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <string_view>
#include <tuple>

#include "contact/normal_force.h"
#include "contact/pair_material.h"
#include "contact/pair_quantities.h"
#include "contact/param_key.h"
#include "core/inline.h"

namespace contact {

// LIGGGHTS normal_model hooke (src/normal_model_hooke.h), SI units.
//
// Stiffness, constant over the whole contact, with V the characteristic velocity [m/s]:
//   kn = (16/15) √R* Y* [15 m* V² / (16 √R* Y*)]^(1/5)        [N/m]
//      = (16/15) Y* √(R* δ_H),  δ_H = [15 m* V² / (16 √R* Y*)]^(2/5) the peak Hertz overlap at V.
// Damping: γn = √[4 m* kn (ln e)² / ((ln e)² + π²)] = 2|β| √(m* kn)   [N s/m]
// Tangential: kt = kn, or kt = 0.285714286 kn with ktToKnUser; γt = γn with tangential_damping
//   (the default), else 0.
// Force on i along n: Fn = kn δ − γn v_n [N]; with limit_force, Fn = max(Fn, 0). Without it Fn
//   may turn attractive near the end of unloading.
// `viscous` is not supported.
struct NormalHooke {
  static constexpr std::string_view kName = "hooke";  // its LIGGGHTS name
  struct Params {
    double characteristic_velocity = 0.0;  // V [m/s], >= 0.01 (LIGGGHTS' SI check)
    bool tangential_damping = true;        // γt = γn, else 0
    bool limit_force = false;              // Fn = max(Fn, 0)
    bool kt_to_kn_user = false;            // kt = 2/7 kn (as 0.285714286, like LIGGGHTS)
  };
  static constexpr std::tuple kParamKeys{
      ParamKey{"characteristic_velocity", &Params::characteristic_velocity},
      ParamKey{"tangential_damping", &Params::tangential_damping},
      ParamKey{"limit_force", &Params::limit_force},
      ParamKey{"kt_to_kn_user", &Params::kt_to_kn_user}};

  static constexpr double kKtToKnUser = 0.285714286;
  static constexpr double kMinCharacteristicVelocity = 1e-2;  // [m/s]

  // Setup-time check; throws drumix::Error.
  static void check(const Params& params, const std::string& where = "");

  // kn [N/m] from V [m/s], R* [m], m* [kg], Y* [Pa].
  static double stiffness(double characteristic_velocity, double r_eff, double m_eff,
                          double youngs_modulus) noexcept {
    const double sqrt_r = std::sqrt(r_eff);
    const double v = characteristic_velocity;
    return 16.0 / 15.0 * sqrt_r * youngs_modulus *
           std::pow(15.0 * m_eff * v * v / (16.0 * sqrt_r * youngs_modulus), 0.2);
  }

  // δ_H [m]: peak overlap of an elastic Hertz impact at V, where the spring kn stores the same
  // energy as Hertz.
  static double hertz_overlap(double characteristic_velocity, double r_eff, double m_eff,
                              double youngs_modulus) noexcept {
    const double v = characteristic_velocity;
    return std::pow(15.0 * m_eff * v * v / (16.0 * std::sqrt(r_eff) * youngs_modulus), 0.4);
  }

  // γn [N s/m] from β (damping_beta), m* [kg] and kn [N/m].
  static double damping(double beta, double m_eff, double kn) noexcept {
    return 2.0 * std::abs(beta) * std::sqrt(m_eff * kn);
  }

  // Closed-form contact duration without limit_force: t_c = π / √(kn/m* − (γn/2m*)²) [s].
  static double contact_time(double kn, double gamma_n, double m_eff) noexcept {
    const double half_rate = gamma_n / (2.0 * m_eff);
    return std::numbers::pi / std::sqrt(kn / m_eff - half_rate * half_rate);
  }

  // What the pair alone decides (ContactModel::Coefficients): kn, kt, γn, γt (fn unused).
  using Coefficients = NormalForce;

  // The contact duration that bounds the time step (dem::ContactTables): the closed form above
  // with this pair's kn and γn [s]. `impact_velocity` is unused: kn has its own V.
  static double contact_time(const Params& params, const PairMaterial& material,
                             const PairQuantities& pair, double /*impact_velocity*/) noexcept;

  // kn, kt, γn, γt of one contact (fn = 0). They depend on the pair only, so an engine may cache
  // them per contact or per (type, radius) pair.
  static Coefficients coefficients(const Params& params, const PairMaterial& material,
                                   const PairQuantities& pair) noexcept {
    NormalForce c;
    c.kn =
        stiffness(params.characteristic_velocity, pair.r_eff, pair.m_eff, material.youngs_modulus);
    c.kt = params.kt_to_kn_user ? kKtToKnUser * c.kn : c.kn;
    c.gamma_n = damping(material.beta, pair.m_eff, c.kn);
    c.gamma_t = params.tangential_damping ? c.gamma_n : 0.0;
    return c;
  }

  // Fn from cached coefficients, overlap δ [m] and normal velocity v_n [m/s]: of one contact
  // (Real = double, c a Coefficients) or of four in lanes (lane l's coefficients at c[l]).
  template <class Real, class C>
  DRUMIX_FORMULA static NormalForceOf<Real> force_of(const Params& params, const C& c, Real delta,
                                                     Real v_n) noexcept {
    using drumix::lanes::gather;
    NormalForceOf<Real> f;
    f.kn = gather(c, &Coefficients::kn);
    f.kt = gather(c, &Coefficients::kt);
    f.gamma_n = gather(c, &Coefficients::gamma_n);
    f.gamma_t = gather(c, &Coefficients::gamma_t);
    set_normal_force(f, delta, v_n, params.limit_force);
    return f;
  }

  DRUMIX_ALWAYS_INLINE static NormalForce force(const Params& params,
                                                const Coefficients& coefficients, double delta,
                                                double v_n) noexcept {
    return force_of(params, coefficients, delta, v_n);
  }

  static NormalForce force(const Params& params, const PairMaterial& material,
                           const PairQuantities& pair, double delta, double v_n) noexcept {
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

  // Elastic energy of the normal spring at overlap δ [J]: kn δ² / 2.
  static double elastic_energy(const Coefficients& c, double delta) noexcept {
    return 0.5 * c.kn * delta * delta;
  }

  // kt at overlap δ [N/m]: constant.
  static double tangential_stiffness(const Coefficients& c, double) noexcept { return c.kt; }
};

inline double NormalHooke::contact_time(const Params& params, const PairMaterial& material,
                                        const PairQuantities& pair, double) noexcept {
  const Coefficients c = coefficients(params, material, pair);
  return contact_time(c.kn, c.gamma_n, pair.m_eff);
}

}  // namespace contact
