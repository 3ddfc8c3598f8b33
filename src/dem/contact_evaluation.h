#pragma once

#include <cmath>
#include <type_traits>

#include "contact/contact_model.h"
#include "contact/kinematics.h"
#include "contact/normal_hertz.h"
#include "contact/normal_hooke.h"
#include "core/inline.h"
#include "core/vec3.h"
#include "dem/contact_tables.h"

namespace dem::detail {

// One contact of model `Model` with the pair-constant coefficients taken from the tables: the
// same composition as contact::ContactModel::force, except that hooke's kn, kt, γn, γt come from
// the cache instead of a pow() per contact and step.
template <class Model>
DRUMIX_ALWAYS_INLINE contact::ContactForces contact_forces(
    const typename Model::Params& params, const ContactCoefficients& c,
    const contact::PairKinematics& k, double dt, bool update_history,
    typename Model::History& history) noexcept {
  using Normal = typename Model::NormalModelType;
  using Tangential = typename Model::TangentialModelType;
  using Rolling = typename Model::RollingModelType;
  contact::NormalForce normal;
  if constexpr (std::is_same_v<Normal, contact::NormalHooke>) {
    normal = Normal::force(params.normal, c.hooke_coefficients, k.delta, k.v_n);
  } else {
    normal = Normal::force(params.normal, c.material, c.quantities, k.delta, k.v_n);
  }
  const contact::TangentialForce tangential = Tangential::force(
      params.tangential, c.material, normal, k, dt, update_history, history.tangential);
  const drumix::Vec3 rolling = Rolling::torque(params.rolling, c.material, c.quantities, normal, k,
                                               dt, update_history, history.rolling);
  contact::ContactForces f;
  f.fn = normal.fn;
  f.force_i = normal.fn * k.n + tangential.force;
  f.torque_i = tangential.torque_i - rolling;
  f.torque_j = tangential.torque_j + rolling;
  return f;
}

// Elastic energy stored in one contact [J].
template <class Model>
inline double contact_energy(const ContactCoefficients& c, const contact::PairKinematics& k,
                             const typename Model::History& history) noexcept {
  using Normal = typename Model::NormalModelType;
  double kn = c.hooke_coefficients.kn;
  double kt = c.hooke_coefficients.kt;
  double normal_factor = 0.5;
  if constexpr (std::is_same_v<Normal, contact::NormalHertz>) {
    const double s = std::sqrt(c.quantities.r_eff * k.delta);
    kn = 4.0 / 3.0 * c.material.youngs_modulus * s;
    kt = 8.0 * c.material.shear_modulus * s;
    normal_factor = 0.4;  // ∫ (4/3)Y*√R* δ^1.5 dδ = (2/5) kn(δ) δ²
  }
  double energy = normal_factor * kn * k.delta * k.delta;
  if constexpr (requires { history.tangential.xi; }) {
    energy += 0.5 * kt * history.tangential.xi.squaredNorm();
  }
  return energy;
}

}  // namespace dem::detail
