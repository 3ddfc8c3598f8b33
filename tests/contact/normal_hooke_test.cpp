#include "contact/normal_hooke.h"

#include <gtest/gtest.h>

#include "contact/materials.h"
#include "contact/pair_material.h"
#include "contact/pair_quantities.h"
#include "core/error.h"
#include "spec_values.h"

namespace contact {
namespace {

using spec::kRelTol;

NormalHooke::Params hooke_params() {
  NormalHooke::Params params;
  params.characteristic_velocity = spec::kCharacteristicVelocity;
  return params;
}

struct HookeRow {
  const char* name;
  PairQuantities pair;
  Material wall;  // the second material
  double r_eff, m_eff, kn, gamma_n, t_c;
};

// The five hooke rows of §10.
std::vector<HookeRow> hooke_rows() {
  const Material glass = spec::glass();
  const Material study_wall{7800.0, 1e7, 0.35};
  const double m = spec::mass();
  const double m5 = spec::small_mass();
  const double r = spec::kRadius;
  const double r5 = spec::kSmallRadius;
  return {
      {"pp 10 mm", pair_quantities(r, m, r, m), glass, 2.5e-3, 7.06858e-4, 7.05164e3, 0.564637,
       1.00270e-3},
      {"pw 10 mm", wall_quantities(r, m), glass, 5e-3, 1.41372e-3, 1.06883e4, 0.983090, 1.15180e-3},
      {"pw 10 mm study wall", wall_quantities(r, m), study_wall, 5e-3, 1.41372e-3, 1.10333e4,
       0.998831, 1.13365e-3},
      {"pp 5 mm", pair_quantities(r5, m5, r5, m5), glass, 1.25e-3, 8.83573e-5, 3.52582e3, 0.141159,
       5.01350e-4},
      {"pp 10-5 mm", pair_quantities(r, m, r5, m5), glass, 1.66667e-3, 1.57080e-4, 4.43824e3,
       0.211166, 5.95806e-4},
  };
}

TEST(NormalHooke, SpecTableRows) {
  for (const HookeRow& row : hooke_rows()) {
    SCOPED_TRACE(row.name);
    const PairMaterial material = make_pair_material(spec::glass(), row.wall, {spec::kRestitution});
    EXPECT_REL(row.pair.r_eff, row.r_eff, kRelTol);
    EXPECT_REL(row.pair.m_eff, row.m_eff, kRelTol);
    const NormalForce c = NormalHooke::coefficients(hooke_params(), material, row.pair);
    EXPECT_REL(c.kn, row.kn, kRelTol);
    EXPECT_REL(c.gamma_n, row.gamma_n, kRelTol);
    EXPECT_REL(NormalHooke::contact_time(c.kn, c.gamma_n, row.pair.m_eff), row.t_c, kRelTol);
    // Defaults: kt = kn, γt = γn.
    EXPECT_EQ(c.kt, c.kn);
    EXPECT_EQ(c.gamma_t, c.gamma_n);
  }
}

TEST(NormalHooke, StiffnessEqualsHertzOverlapForm) {
  const PairMaterial material = spec::pair_material();
  const PairQuantities pp = spec::pp();
  const double delta_h = NormalHooke::hertz_overlap(spec::kCharacteristicVelocity, pp.r_eff,
                                                    pp.m_eff, material.youngs_modulus);
  EXPECT_REL(delta_h, 6.33215e-4, kRelTol);
  const double kn = NormalHooke::stiffness(spec::kCharacteristicVelocity, pp.r_eff, pp.m_eff,
                                           material.youngs_modulus);
  EXPECT_REL(kn, 16.0 / 15.0 * material.youngs_modulus * std::sqrt(pp.r_eff * delta_h), 1e-12);
}

TEST(NormalHooke, TangentialOptions) {
  const PairMaterial material = spec::pair_material();
  NormalHooke::Params params = hooke_params();
  params.kt_to_kn_user = true;
  NormalForce c = NormalHooke::coefficients(params, material, spec::pp());
  EXPECT_REL(c.kn, 7.05164e3, kRelTol);
  EXPECT_REL(c.kt, 2.01475e3, kRelTol);
  EXPECT_REL(c.gamma_t, 0.564637, kRelTol);  // ktToKnUser leaves γt alone
  params = hooke_params();
  params.tangential_damping = false;
  c = NormalHooke::coefficients(params, material, spec::pp());
  EXPECT_EQ(c.gamma_t, 0.0);
  EXPECT_REL(c.gamma_n, 0.564637, kRelTol);
}

TEST(NormalHooke, SpecForces) {
  const PairMaterial material = spec::pair_material();
  NormalHooke::Params params = hooke_params();
  EXPECT_REL(NormalHooke::force(params, material, spec::pp(), 1e-4, -0.5).fn, 0.987482, kRelTol);
  EXPECT_REL(NormalHooke::force(params, material, spec::pp(), 1e-5, 1.5).fn, -0.776439, kRelTol);
  params.limit_force = true;
  EXPECT_REL(NormalHooke::force(params, material, spec::pp(), 1e-4, -0.5).fn, 0.987482, kRelTol);
  EXPECT_EQ(NormalHooke::force(params, material, spec::pp(), 1e-5, 1.5).fn, 0.0);
}

TEST(NormalHooke, CachedCoefficientsGiveSameForce) {
  const PairMaterial material = spec::pair_material();
  const NormalHooke::Params params = hooke_params();
  const NormalForce c = NormalHooke::coefficients(params, material, spec::pp());
  const NormalForce a = NormalHooke::force(params, c, 3e-5, -0.2);
  const NormalForce b = NormalHooke::force(params, material, spec::pp(), 3e-5, -0.2);
  EXPECT_EQ(a.fn, b.fn);
  EXPECT_EQ(a.kn, b.kn);
  EXPECT_EQ(a.gamma_t, b.gamma_t);
}

TEST(NormalHooke, CheckCharacteristicVelocity) {
  NormalHooke::Params params = hooke_params();
  EXPECT_NO_THROW(NormalHooke::check(params));
  params.characteristic_velocity = 1e-2;
  EXPECT_NO_THROW(NormalHooke::check(params));
  params.characteristic_velocity = 0.009;
  EXPECT_THROW(NormalHooke::check(params, "job.json: /contact"), drumix::Error);
  params.characteristic_velocity = 0.0;
  EXPECT_THROW(NormalHooke::check(params), drumix::Error);
}

}  // namespace
}  // namespace contact
