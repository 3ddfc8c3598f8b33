#pragma once

#include <gtest/gtest.h>

#include <cmath>

#include "contact/materials.h"
#include "contact/pair_material.h"
#include "contact/pair_quantities.h"

// The inputs of §10 of docs/contact-models.md (LIGGGHTS 3.8.0 worked examples) and the
// tolerance the unit tests hold the printed numbers to.
namespace contact::spec {

// Values printed with 6 or more significant digits are matched to this relative tolerance; the
// rounding of the print itself is at most 5e-6 relative.
inline constexpr double kRelTol = 1e-5;

inline constexpr double kRadius = 5e-3;  // bead of diameter 10 mm [m]
inline constexpr double kSmallRadius = 2.5e-3;
inline constexpr double kYoungsModulus = 1e7;
inline constexpr double kPoissonRatio = 0.22;
inline constexpr double kRestitution = 0.67;
inline constexpr double kDensity = 2700.0;
inline constexpr double kCharacteristicVelocity = 2.0;

inline Material glass() { return {kDensity, kYoungsModulus, kPoissonRatio}; }

inline double mass() { return sphere_mass(kDensity, kRadius); }
inline double small_mass() { return sphere_mass(kDensity, kSmallRadius); }

inline PairMaterial pair_material(double friction = 0.0, double rolling_friction = 0.0,
                                  double rolling_viscous_damping = 0.0) {
  return make_pair_material(glass(), glass(),
                            {kRestitution, friction, rolling_friction, rolling_viscous_damping});
}

// Two 10 mm beads.
inline PairQuantities pp() { return pair_quantities(kRadius, mass(), kRadius, mass()); }

// A 10 mm bead on a wall.
inline PairQuantities pw() { return wall_quantities(kRadius, mass()); }

}  // namespace contact::spec

// |actual − expected| <= tol·|expected|.
#define EXPECT_REL(actual, expected, tol) \
  EXPECT_NEAR((actual), (expected), (tol)*std::abs(static_cast<double>(expected)))
#define ASSERT_REL(actual, expected, tol) \
  ASSERT_NEAR((actual), (expected), (tol)*std::abs(static_cast<double>(expected)))
