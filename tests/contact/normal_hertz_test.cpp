#include "contact/normal_hertz.h"

#include <gtest/gtest.h>

#include "spec_values.h"

namespace contact {
namespace {

using spec::kRelTol;

TEST(NormalHertz, SpecPairAtDelta1e4) {
  const PairMaterial material = spec::pair_material();
  const PairQuantities pp = spec::pp();
  const NormalHertz::Params params;
  const NormalForce f = NormalHertz::force(params, material, pp, 1e-4, 0.0);
  EXPECT_REL(f.kn, 3.50287e3, kRelTol);
  EXPECT_REL(NormalHertz::normal_stiffness(material.youngs_modulus, pp.r_eff, 1e-4), 5.25431e3,
             kRelTol);
  EXPECT_REL(NormalHertz::tangential_stiffness(material.shear_modulus, pp.r_eff, 1e-4), 4.60490e3,
             kRelTol);
  EXPECT_REL(f.kt, 4.60490e3, kRelTol);
  EXPECT_REL(f.gamma_n, 0.444930, kRelTol);
  EXPECT_REL(f.gamma_t, 0.416528, kRelTol);
  EXPECT_REL(f.fn, 0.350287, kRelTol);
  EXPECT_REL(NormalHertz::force(params, material, pp, 1e-4, -0.5).fn, 0.572752, kRelTol);
}

TEST(NormalHertz, SpecWallAtDelta1e4) {
  const NormalForce f =
      NormalHertz::force(NormalHertz::Params{}, spec::pair_material(), spec::pw(), 1e-4, 0.0);
  EXPECT_REL(f.kn, 4.95381e3, kRelTol);
  EXPECT_REL(f.kt, 6.51231e3, kRelTol);
  EXPECT_REL(f.gamma_n, 0.748280, kRelTol);
  EXPECT_REL(f.gamma_t, 0.700513, kRelTol);
}

TEST(NormalHertz, ElasticForceIsPowerThreeHalves) {
  const PairMaterial material = spec::pair_material();
  const PairQuantities pp = spec::pp();
  for (double delta : {1e-6, 1e-5, 3e-4}) {
    const NormalForce f = NormalHertz::force(NormalHertz::Params{}, material, pp, delta, 0.0);
    EXPECT_REL(f.fn,
               4.0 / 3.0 * material.youngs_modulus * std::sqrt(pp.r_eff) * std::pow(delta, 1.5),
               1e-12);
  }
}

TEST(NormalHertz, Switches) {
  NormalHertz::Params params;
  params.tangential_damping = false;
  const PairMaterial material = spec::pair_material();
  NormalForce f = NormalHertz::force(params, material, spec::pp(), 1e-4, 0.0);
  EXPECT_EQ(f.gamma_t, 0.0);
  EXPECT_REL(f.gamma_n, 0.444930, kRelTol);
  // Unloading fast at small δ: attractive without limit_force, clamped to 0 with it.
  f = NormalHertz::force(params, material, spec::pp(), 1e-6, 1.5);
  EXPECT_LT(f.fn, 0.0);
  params.limit_force = true;
  f = NormalHertz::force(params, material, spec::pp(), 1e-6, 1.5);
  EXPECT_EQ(f.fn, 0.0);
}

}  // namespace
}  // namespace contact
