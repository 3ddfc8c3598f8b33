#pragma once

#include <string>

#include "contact/materials.h"

namespace contact {

// Coefficients given per pair of material types (LIGGGHTS' peratomtypepair properties).
struct PairCoefficients {
  double restitution = 1.0;              // e, 0.05 < e <= 1
  double friction = 0.0;                 // μ (coefficientFriction), >= 0
  double rolling_friction = 0.0;         // μ_r (coefficientRollingFriction), >= 0
  double rolling_viscous_damping = 0.0;  // η_r (coefficientRollingViscousDamping, epsd), >= 0
  double cohesion_energy_density = 0.0;  // k [J/m³] (cohesionEnergyDensity, cohesion models), >= 0
};

// Mixed properties of one pair of material types, computed once at setup and read by the contact
// models in the loop. A wall uses its own material as the second one.
struct PairMaterial {
  double youngs_modulus = 0.0;           // Y* [Pa]
  double shear_modulus = 0.0;            // G* [Pa]
  double restitution = 1.0;              // e [-]
  double beta = 0.0;                     // β = ln e / √((ln e)² + π²) [-], <= 0
  double friction = 0.0;                 // μ [-]
  double rolling_friction = 0.0;         // μ_r [-]
  double rolling_viscous_damping = 0.0;  // η_r [-]
  double cohesion_energy_density = 0.0;  // k [J/m³]
};

// β = ln e / √((ln e)² + π²), the damping factor of both normal models (negative for e < 1).
double damping_beta(double restitution);

// Checks both materials and the coefficients (check_material, check_restitution; μ, μ_r, η_r, k
// finite and >= 0)
// and mixes them (§0 of the spec). Throws drumix::Error naming `where`.
PairMaterial make_pair_material(const Material& a, const Material& b,
                                const PairCoefficients& coefficients,
                                const MaterialCheckOptions& options = {},
                                const std::string& where = "");

}  // namespace contact
