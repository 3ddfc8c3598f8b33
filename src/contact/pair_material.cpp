#include "contact/pair_material.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/error.h"

namespace contact {

namespace {

void check_non_negative(double value, const char* name, const std::string& where) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    std::ostringstream message;
    message << "contact: " << name << " must be a finite number >= 0, got " << value;
    throw drumix::Error(where, message.str());
  }
}

}  // namespace

double damping_beta(double restitution) {
  const double log_e = std::log(restitution);
  return log_e / std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
}

PairMaterial make_pair_material(const Material& a, const Material& b,
                                const PairCoefficients& coefficients,
                                const MaterialCheckOptions& options, const std::string& where) {
  check_material(a, options, where);
  check_material(b, options, where);
  check_restitution(coefficients.restitution, where);
  check_non_negative(coefficients.friction, "coefficient of friction", where);
  check_non_negative(coefficients.rolling_friction, "coefficient of rolling friction", where);
  check_non_negative(coefficients.rolling_viscous_damping, "coefficient of rolling viscous damping",
                     where);
  check_non_negative(coefficients.cohesion_energy_density, "cohesion energy density", where);
  PairMaterial pair;
  pair.youngs_modulus = effective_youngs_modulus(a, b);
  pair.shear_modulus = effective_shear_modulus(a, b);
  pair.restitution = coefficients.restitution;
  pair.beta = damping_beta(coefficients.restitution);
  pair.friction = coefficients.friction;
  pair.rolling_friction = coefficients.rolling_friction;
  pair.rolling_viscous_damping = coefficients.rolling_viscous_damping;
  pair.cohesion_energy_density = coefficients.cohesion_energy_density;
  return pair;
}

}  // namespace contact
