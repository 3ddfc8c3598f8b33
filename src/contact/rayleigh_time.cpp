#include "contact/rayleigh_time.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/error.h"

namespace contact {

double rayleigh_time(const Material& material, double radius, const std::string& where) {
  check_material(material, {.soft_particles = true, .hard_particles = true}, where);
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    std::ostringstream message;
    message << "contact: Rayleigh time needs a radius > 0 m, got " << radius;
    throw drumix::Error(where, message.str());
  }
  const double nu = material.poisson_ratio;
  return std::numbers::pi * radius * std::sqrt(material.density / shear_modulus(material)) /
         (0.1631 * nu + 0.8766);
}

}  // namespace contact
