#include "contact/materials.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace contact {

namespace {

std::string format(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

[[noreturn]] void fail(const std::string& where, const std::string& message) {
  throw drumix::Error(where, "contact: " + message);
}

}  // namespace

void check_material(const Material& material, const MaterialCheckOptions& options,
                    const std::string& where) {
  // Negated comparisons so that NaN fails every check.
  if (!(material.density > 0.0) || !std::isfinite(material.density)) {
    fail(where, "density must be > 0 kg/m^3, got " + format(material.density));
  }
  const double y = material.youngs_modulus;
  if (!(y > 0.0) || !std::isfinite(y)) {
    fail(where, "Young's modulus must be > 0 Pa, got " + format(y));
  }
  if (!options.soft_particles && y < kMinYoungsModulus) {
    fail(where, "Young's modulus " + format(y) + " Pa is below " + format(kMinYoungsModulus) +
                    " Pa, LIGGGHTS' lower limit (set soft_particles to allow it)");
  }
  if (!options.hard_particles && y > kMaxYoungsModulus) {
    fail(where, "Young's modulus " + format(y) + " Pa is above " + format(kMaxYoungsModulus) +
                    " Pa, LIGGGHTS' upper limit (set hard_particles to allow it)");
  }
  const double nu = material.poisson_ratio;
  if (!(nu >= 0.0 && nu <= 0.5)) {
    fail(where, "Poisson's ratio must lie in [0, 0.5], got " + format(nu));
  }
}

void check_restitution(double restitution, const std::string& where) {
  if (!(restitution > 0.05 && restitution <= 1.0)) {
    fail(where,
         "coefficient of restitution must satisfy 0.05 < e <= 1, got " + format(restitution));
  }
}

}  // namespace contact
