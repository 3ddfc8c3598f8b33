// The elastic energy a contact model reports (ContactModel::elastic_energy, which the engine's
// energy budget sums) against the work of its own elastic force: ∫0^δ Fn(δ', v_n = 0) dδ' by
// Simpson's rule (1000 intervals: exact for hooke's line, ~1e-9 relative for hertz's δ^1.5: the
// tolerance is 1e-8), plus kt |ξ|² / 2 of the tangential spring with kt as the force evaluation
// gives it.

#include <gtest/gtest.h>

#include "contact/contact_model.h"
#include "contact/normal_hertz.h"
#include "contact/normal_hooke.h"
#include "contact/rolling_none.h"
#include "contact/tangential_history.h"
#include "contact/tangential_no_history.h"
#include "spec_values.h"

namespace contact {
namespace {

template <class Normal>
double work_of_elastic_force(const typename Normal::Params& params,
                             const typename Normal::Coefficients& c, double delta) {
  constexpr int kIntervals = 1000;
  const double h = delta / kIntervals;
  double sum = 0.0;
  for (int k = 0; k <= kIntervals; ++k) {
    const double weight = k == 0 || k == kIntervals ? 1.0 : (k % 2 ? 4.0 : 2.0);
    sum += weight * Normal::force(params, c, k * h, 0.0).fn;
  }
  return sum * h / 3.0;
}

template <class Normal, class Tangential>
void expect_energy_is_the_springs_work(const typename Normal::Params& normal_params) {
  using Model = ContactModel<Normal, Tangential, RollingNone>;
  typename Model::Params params{};
  params.normal = normal_params;
  const auto c = Model::coefficients(params, spec::pair_material(0.5), spec::pp());
  PairKinematics k;
  k.delta = 1e-4;
  typename Model::History history{};
  double spring = 0.0;
  if constexpr (requires { history.tangential.xi; }) {
    history.tangential.xi = drumix::Vec3(2e-5, -1e-5, 0.0);
    spring = 0.5 * Normal::force(params.normal, c.normal, k.delta, 0.0).kt *
             history.tangential.xi.squaredNorm();
  }
  const double expected = work_of_elastic_force<Normal>(params.normal, c.normal, k.delta) + spring;
  EXPECT_NEAR(Model::elastic_energy(c, k, history), expected, 1e-8 * expected);
}

TEST(ContactEnergy, HookeIsItsSpringsWork) {
  NormalHooke::Params hooke;
  hooke.characteristic_velocity = spec::kCharacteristicVelocity;
  expect_energy_is_the_springs_work<NormalHooke, TangentialHistory>(hooke);
  expect_energy_is_the_springs_work<NormalHooke, TangentialNoHistory>(hooke);
}

TEST(ContactEnergy, HertzIsItsSpringsWork) {
  expect_energy_is_the_springs_work<NormalHertz, TangentialHistory>({});
  expect_energy_is_the_springs_work<NormalHertz, TangentialNoHistory>({});
}

// The worked number of the Hertz pair (docs/contact-models.md): kn = 3.50287e3 N/m at δ = 1e-4 m,
// so (2/5) kn δ² = 1.40115e-5 J.
TEST(ContactEnergy, HertzPairAtDelta1e4) {
  const auto c = NormalHertz::coefficients({}, spec::pair_material(), spec::pp());
  EXPECT_REL(NormalHertz::elastic_energy(c, 1e-4), 1.40115e-5, spec::kRelTol);
}

}  // namespace
}  // namespace contact
