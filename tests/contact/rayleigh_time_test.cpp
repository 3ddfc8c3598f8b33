#include "contact/rayleigh_time.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "spec_values.h"

namespace contact {
namespace {

// §10 prints the Rayleigh times with 4 significant digits and the time step with 3; they are
// matched to half a unit of their last printed digit.
TEST(RayleighTime, SpecValues) {
  const Material glass = spec::glass();
  EXPECT_NEAR(rayleigh_time(glass, 5e-3), 4.418e-4, 0.0005e-4);
  EXPECT_NEAR(rayleigh_time(glass, 2.5e-3), 2.209e-4, 0.0005e-4);
  EXPECT_NEAR(0.2 * rayleigh_time(glass, 2.5e-3), 4.42e-5, 0.005e-5);
}

TEST(RayleighTime, Formula) {
  const Material glass = spec::glass();
  const double g = 1e7 / (2.0 * 1.22);
  const double expected =
      3.14159265358979 * 5e-3 * std::sqrt(2700.0 / g) / (0.1631 * 0.22 + 0.8766);
  EXPECT_REL(rayleigh_time(glass, 5e-3), expected, 1e-12);
  EXPECT_REL(rayleigh_time(glass, 5e-3), 2.0 * rayleigh_time(glass, 2.5e-3), 1e-14);
}

TEST(RayleighTime, Rejects) {
  EXPECT_THROW(rayleigh_time(spec::glass(), 0.0), drumix::Error);
  Material bad = spec::glass();
  bad.density = -1.0;
  EXPECT_THROW(rayleigh_time(bad, 5e-3), drumix::Error);
  Material soft = spec::glass();
  soft.youngs_modulus = 1e5;  // below LIGGGHTS' limit, but a Rayleigh time still exists
  EXPECT_NO_THROW(rayleigh_time(soft, 5e-3));
}

}  // namespace
}  // namespace contact
