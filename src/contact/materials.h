#pragma once

#include <numbers>
#include <string>

namespace contact {

// Bulk properties of one particle or wall material, SI.
struct Material {
  double density = 0.0;         // ρ [kg/m³]
  double youngs_modulus = 0.0;  // Y [Pa]
  double poisson_ratio = 0.0;   // ν [-]
};

// LIGGGHTS' sanity limits on Y in SI units, 5e6 Pa <= Y <= 1e9 Pa. `soft_particles` lifts the
// lower bound and `hard_particles` the upper one, as the LIGGGHTS keywords of the same names do.
struct MaterialCheckOptions {
  bool soft_particles = false;
  bool hard_particles = false;
};

inline constexpr double kMinYoungsModulus = 5e6;  // [Pa]
inline constexpr double kMaxYoungsModulus = 1e9;  // [Pa]

// Checks ρ > 0, Y within the limits above (Y > 0 always) and 0 <= ν <= 0.5. Throws drumix::Error
// with `where` (e.g. "study.json: /materials/glass") and a message starting "contact: ".
void check_material(const Material& material, const MaterialCheckOptions& options = {},
                    const std::string& where = "");

// Checks 0.05 < e <= 1 (LIGGGHTS' range for coefficientRestitution); throws drumix::Error.
void check_restitution(double restitution, const std::string& where = "");

// Y* = 1 / [ (1−ν_a²)/Y_a + (1−ν_b²)/Y_b ]  [Pa]
inline double effective_youngs_modulus(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

// G* = 1 / [ 2(2−ν_a)(1+ν_a)/Y_a + 2(2−ν_b)(1+ν_b)/Y_b ]  [Pa]
// (= 1/[(2−ν_a)/G_a + (2−ν_b)/G_b] with G = Y/(2(1+ν))).
inline double effective_shear_modulus(const Material& a, const Material& b) {
  return 1.0 / (2.0 * (2.0 - a.poisson_ratio) * (1.0 + a.poisson_ratio) / a.youngs_modulus +
                2.0 * (2.0 - b.poisson_ratio) * (1.0 + b.poisson_ratio) / b.youngs_modulus);
}

// Shear modulus G = Y / (2(1+ν))  [Pa]
inline double shear_modulus(const Material& material) {
  return material.youngs_modulus / (2.0 * (1.0 + material.poisson_ratio));
}

// Mass of a sphere of radius `radius` [m]: m = (4/3)π R³ ρ  [kg]
inline double sphere_mass(double density, double radius) {
  return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius * density;
}

}  // namespace contact
