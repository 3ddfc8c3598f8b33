#include "contact/materials.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "contact/pair_material.h"
#include "core/error.h"
#include "spec_values.h"

namespace contact {
namespace {

using spec::kRelTol;

TEST(Materials, SpecMass) { EXPECT_REL(spec::mass(), 1.413717e-3, kRelTol); }

TEST(Materials, SpecEffectiveModuli) {
  const Material glass = spec::glass();
  EXPECT_REL(effective_youngs_modulus(glass, glass), 5.254309e6, kRelTol);
  EXPECT_REL(effective_shear_modulus(glass, glass), 1.151225e6, kRelTol);
}

TEST(Materials, SameMaterialShortcut) {
  const Material glass = spec::glass();
  const double nu = glass.poisson_ratio;
  EXPECT_REL(effective_youngs_modulus(glass, glass), glass.youngs_modulus / (2.0 * (1.0 - nu * nu)),
             1e-14);
}

TEST(Materials, StudyWall) {
  const Material glass = spec::glass();
  const Material wall{7800.0, 1e7, 0.35};
  EXPECT_REL(effective_youngs_modulus(glass, wall), 5.46717e6, kRelTol);
  EXPECT_REL(effective_shear_modulus(glass, wall), 1.13660e6, kRelTol);
  // Symmetric in its arguments.
  EXPECT_DOUBLE_EQ(effective_shear_modulus(wall, glass), effective_shear_modulus(glass, wall));
}

TEST(Materials, ShearModulusEqualsTextbookForm) {
  const Material a{2500.0, 7e7, 0.3};
  const Material b{1200.0, 2e8, 0.45};
  const double textbook = 1.0 / ((2.0 - a.poisson_ratio) / shear_modulus(a) +
                                 (2.0 - b.poisson_ratio) / shear_modulus(b));
  EXPECT_REL(effective_shear_modulus(a, b), textbook, 1e-14);
}

TEST(Materials, DampingBeta) {
  EXPECT_REL(std::log(spec::kRestitution), -0.400478, kRelTol);
  EXPECT_REL(damping_beta(spec::kRestitution), -0.126453, kRelTol);
  EXPECT_EQ(damping_beta(1.0), 0.0);
}

TEST(Materials, AcceptsSpecMaterial) { EXPECT_NO_THROW(check_material(spec::glass())); }

TEST(Materials, YoungsModulusLimits) {
  Material soft = spec::glass();
  soft.youngs_modulus = 1e6;
  EXPECT_THROW(check_material(soft), drumix::Error);
  EXPECT_NO_THROW(check_material(soft, {.soft_particles = true}));
  Material hard = spec::glass();
  hard.youngs_modulus = 7e10;
  EXPECT_THROW(check_material(hard), drumix::Error);
  EXPECT_THROW(check_material(hard, {.soft_particles = true}), drumix::Error);
  EXPECT_NO_THROW(check_material(hard, {.hard_particles = true}));
  Material edge = spec::glass();
  edge.youngs_modulus = kMinYoungsModulus;
  EXPECT_NO_THROW(check_material(edge));
  edge.youngs_modulus = kMaxYoungsModulus;
  EXPECT_NO_THROW(check_material(edge));
  Material zero = spec::glass();
  zero.youngs_modulus = 0.0;
  EXPECT_THROW(check_material(zero, {.soft_particles = true}), drumix::Error);
}

TEST(Materials, PoissonRatioAndDensity) {
  for (double nu : {-0.01, 0.51, std::nan("")}) {
    Material m = spec::glass();
    m.poisson_ratio = nu;
    EXPECT_THROW(check_material(m), drumix::Error) << nu;
  }
  for (double nu : {0.0, 0.5}) {
    Material m = spec::glass();
    m.poisson_ratio = nu;
    EXPECT_NO_THROW(check_material(m)) << nu;
  }
  Material m = spec::glass();
  m.density = 0.0;
  EXPECT_THROW(check_material(m), drumix::Error);
}

TEST(Materials, Restitution) {
  EXPECT_THROW(check_restitution(0.05), drumix::Error);
  EXPECT_THROW(check_restitution(1.01), drumix::Error);
  EXPECT_THROW(check_restitution(0.0), drumix::Error);
  EXPECT_NO_THROW(check_restitution(0.0501));
  EXPECT_NO_THROW(check_restitution(1.0));
}

TEST(Materials, ErrorNamesPlaceAndValue) {
  Material m = spec::glass();
  m.youngs_modulus = 1e5;
  try {
    check_material(m, {}, "study.json: /materials/glass");
    FAIL() << "no error";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), "study.json: /materials/glass");
    EXPECT_NE(e.message().find("contact: "), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("soft_particles"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("100000"), std::string::npos) << e.message();
  }
}

TEST(PairMaterial, MixesAndChecks) {
  const PairMaterial pair = make_pair_material(spec::glass(), spec::glass(), {0.67, 0.5, 0.1, 0.3});
  EXPECT_REL(pair.youngs_modulus, 5.254309e6, kRelTol);
  EXPECT_REL(pair.shear_modulus, 1.151225e6, kRelTol);
  EXPECT_REL(pair.beta, -0.126453, kRelTol);
  EXPECT_EQ(pair.friction, 0.5);
  EXPECT_EQ(pair.rolling_friction, 0.1);
  EXPECT_EQ(pair.rolling_viscous_damping, 0.3);
  EXPECT_THROW(make_pair_material(spec::glass(), spec::glass(), {0.03, 0.5, 0.0, 0.0}),
               drumix::Error);
  EXPECT_THROW(make_pair_material(spec::glass(), spec::glass(), {0.67, -0.1, 0.0, 0.0}),
               drumix::Error);
  EXPECT_THROW(make_pair_material(spec::glass(), spec::glass(), {0.67, 0.5, -1.0, 0.0}),
               drumix::Error);
  EXPECT_THROW(make_pair_material(spec::glass(), spec::glass(), {0.67, 0.5, 0.0, -1.0}),
               drumix::Error);
  Material soft = spec::glass();
  soft.youngs_modulus = 1e6;
  EXPECT_THROW(make_pair_material(spec::glass(), soft, {}), drumix::Error);
  EXPECT_NO_THROW(make_pair_material(spec::glass(), soft, {}, {.soft_particles = true}));
}

}  // namespace
}  // namespace contact
