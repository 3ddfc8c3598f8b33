// The lane form of every contact model (four contacts at once in AVX2 registers) against the
// scalar form, contact by contact: kinematics, forces, torques and the updated history must be
// the same bits, for sticking and sliding contacts, attractive normal forces under limit_force,
// and rolling contacts without relative rotation.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>

#include "contact/cohesion_sjkr.h"
#include "contact/contact_model.h"
#include "contact/kinematics.h"
#include "contact/normal_hertz.h"
#include "contact/normal_hooke.h"
#include "contact/pair_material.h"
#include "contact/rolling_cdt.h"
#include "contact/rolling_none.h"
#include "contact/tangential_history.h"
#include "core/lanes.h"

namespace contact {
namespace {

using drumix::Vec3;

#if DRUMIX_HAVE_LANES

constexpr int kLanes = drumix::lanes::kWidth;

// What one contact gives: force_i, torque_i, torque_j, then its history's doubles.
template <class Model>
struct Result {
  double forces[9];
  typename Model::History history;
};

DRUMIX_LANES drumix::lanes::Vec3 lanes_of(const ParticleState* s, Vec3 ParticleState::*member) {
  const double* p[kLanes];
  for (int l = 0; l < kLanes; ++l) p[l] = (s[l].*member).data();
  return drumix::lanes::gather_vec3(p);
}

template <class Model>
constexpr bool kHasSpring = requires(typename Model::History h) {
  h.tangential.xi;
};

// The four contacts (i[l], j[l]) through the lane form, with update_history.
template <class Model>
DRUMIX_LANES_ENTRY void lane_results(const typename Model::Params& params,
                                     const typename Model::Coefficients* const* c,
                                     const ParticleState* i, const ParticleState* j, double dt,
                                     typename Model::History* history, Result<Model>* out) {
  using namespace drumix::lanes;
  const drumix::lanes::Vec3 d =
      lanes_of(i, &ParticleState::position) - lanes_of(j, &ParticleState::position);
  const Real radius_i{i[0].radius, i[1].radius, i[2].radius, i[3].radius};
  const Real radius_j{j[0].radius, j[1].radius, j[2].radius, j[3].radius};
  const LanePairKinematics k = pair_kinematics_lanes(
      d, squared_norm(d), radius_i, radius_j, lanes_of(i, &ParticleState::velocity),
      lanes_of(j, &ParticleState::velocity), lanes_of(i, &ParticleState::angular_velocity),
      lanes_of(j, &ParticleState::angular_velocity));
  typename Model::History* h[kLanes] = {&history[0], &history[1], &history[2], &history[3]};
  typename Model::LaneHistory lane_history = Model::load_lanes(h);
  const typename Model::LaneForces f = Model::force_lanes(params, c, k, dt, lane_history);
  const bool keep[kLanes] = {true, true, true, true};
  Model::store_lanes(lane_history, h, keep);
  for (int l = 0; l < kLanes; ++l) {
    store_lane(f.force_i, l, out[l].forces);
    store_lane(f.torque_i, l, out[l].forces + 3);
    store_lane(f.torque_j, l, out[l].forces + 6);
    out[l].history = history[l];
  }
}

template <class Model>
Result<Model> scalar_result(const typename Model::Params& params,
                            const typename Model::Coefficients& c, const ParticleState& i,
                            const ParticleState& j, double dt, typename Model::History history) {
  const Vec3 d = i.position - j.position;
  const PairKinematics k = pair_kinematics_at(d, d.squaredNorm(), i, j);
  const ContactForces f = Model::force(params, c, k, dt, /*update_history=*/true, history);
  Result<Model> r;
  for (int a = 0; a < 3; ++a) {
    r.forces[a] = f.force_i[a];
    r.forces[3 + a] = f.torque_i[a];
    r.forces[6 + a] = f.torque_j[a];
  }
  r.history = history;
  return r;
}

// Bits of a double, so that -0 and +0 (and NaNs) differ.
std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// Random overlapping pairs of 5 mm and 2.5 mm glass beads: overlaps up to 0.2 mm, speeds up to
// 1 m/s, spins up to 100 rad/s (none in some pairs, the same on both beads in others: no relative
// rotation), tangential springs from nothing to far beyond the Coulomb limit.
template <class Model>
void expect_lanes_equal_scalar(const typename Model::Params& params, const std::string& what) {
  std::mt19937_64 random(2026);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto vector = [&](double scale) -> Vec3 {
    const double x = unit(random);
    const double y = unit(random);
    return Vec3(x, y, unit(random)) * scale;
  };
  const Material glass{2500.0, 6.4e7, 0.2};
  const Material steel{7800.0, 2e8, 0.3};
  std::vector<typename Model::Coefficients> tables;
  // The cohesion energy densities (read by cohesion models only) make the cohesive force from
  // nothing to beyond the elastic one.
  for (const auto& [a, b, e, mu, mu_r, k] : {std::tuple{glass, glass, 0.67, 0.5, 0.01, 3e5},
                                             std::tuple{glass, steel, 0.9, 0.2, 0.0, 0.0},
                                             std::tuple{glass, glass, 0.3, 0.0, 0.025, 3e6}}) {
    const PairMaterial m = make_pair_material(a, b, PairCoefficients{e, mu, mu_r, 0.0, k});
    for (const auto& [ri, rj] : {std::pair{0.005, 0.0025}, std::pair{0.005, 0.005}}) {
      const double mi = sphere_mass(a.density, ri);
      const double mj = sphere_mass(b.density, rj);
      tables.push_back(Model::coefficients(params, m, pair_quantities(ri, mi, rj, mj)));
    }
  }
  int sliding = 0;
  int attractive = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    ParticleState i[kLanes];
    ParticleState j[kLanes];
    const typename Model::Coefficients* c[kLanes];
    typename Model::History history[kLanes];
    for (int l = 0; l < kLanes; ++l) {
      c[l] = &tables[random() % tables.size()];
      i[l].radius = 0.005;
      j[l].radius = (random() % 2) ? 0.005 : 0.0025;
      i[l].position = vector(0.1);
      const Vec3 direction = vector(1.0).normalized();
      const double overlap = 2e-4 * (0.5 + 0.5 * unit(random));
      j[l].position = i[l].position - direction * (i[l].radius + j[l].radius - overlap);
      i[l].velocity = vector(1.0);
      j[l].velocity = vector(1.0);
      const int spin = static_cast<int>(random() % 3);
      i[l].angular_velocity = spin == 0 ? Vec3::Zero() : vector(100.0);
      j[l].angular_velocity = spin == 1 ? i[l].angular_velocity : vector(100.0);
      if constexpr (kHasSpring<Model>) {
        history[l].tangential.xi = vector(1e-4 * std::pow(10.0, unit(random) * 2.0));
      }
    }
    Result<Model> lanes[kLanes];
    typename Model::History lane_history[kLanes];
    std::copy(history, history + kLanes, lane_history);
    lane_results<Model>(params, c, i, j, 1e-5, lane_history, lanes);
    for (int l = 0; l < kLanes; ++l) {
      const Result<Model> scalar =
          scalar_result<Model>(params, *c[l], i[l], j[l], 1e-5, history[l]);
      for (int a = 0; a < 9; ++a) {
        ASSERT_EQ(bits(lanes[l].forces[a]), bits(scalar.forces[a]))
            << what << ", trial " << trial << ", lane " << l << ", component " << a << ": "
            << lanes[l].forces[a] << " against " << scalar.forces[a];
      }
      ASSERT_EQ(std::memcmp(&lanes[l].history, &scalar.history, sizeof scalar.history), 0)
          << what << ", trial " << trial << ", lane " << l << ": the updated history";
      if constexpr (kHasSpring<Model>) {
        // A sliding contact's spring is cut back to the Coulomb limit: it is not the projected
        // increment that a sticking contact keeps.
        const Vec3 d = i[l].position - j[l].position;
        const PairKinematics k = pair_kinematics_at(d, d.squaredNorm(), i[l], j[l]);
        const Vec3 stretched = history[l].tangential.xi + k.v_tr * 1e-5;
        sliding += scalar.history.tangential.xi != stretched - stretched.dot(k.n) * k.n;
        attractive += Vec3(scalar.forces[0], scalar.forces[1], scalar.forces[2]).dot(k.n) < 0.0;
      }
    }
  }
  if constexpr (kHasSpring<Model>) {
    // Both branches of the Coulomb test, and attractive forces, were exercised.
    EXPECT_GT(sliding, 1000) << what;
    EXPECT_LT(sliding, 15000) << what;
    if (!params.normal.limit_force) {
      EXPECT_GT(attractive, 50) << what;
    }
  }
}

template <class Normal, class Rolling, class Cohesion = CohesionOff>
void expect_model(const std::string& name, bool limit_force, bool torsion_torque,
                  bool tangential_reduce = false) {
  using Model = ContactModel<Normal, TangentialHistory, Rolling, Cohesion>;
  typename Model::Params params;
  if constexpr (requires { params.cohesion.tangential_reduce; }) {
    params.cohesion.tangential_reduce = tangential_reduce;
  }
  params.normal.limit_force = limit_force;
  if constexpr (requires { params.normal.characteristic_velocity; }) {
    params.normal.characteristic_velocity = 2.0;
  }
  if constexpr (requires { params.rolling.torsion_torque; }) {
    params.rolling.torsion_torque = torsion_torque;
  }
  expect_lanes_equal_scalar<Model>(params, name);
}

#endif

TEST(ContactLanes, EveryModelsLaneFormGivesTheScalarBits) {
  if (!drumix::lanes::kBuilt || !drumix::lanes::cpu_has_lanes()) {
    GTEST_SKIP() << "this build or CPU has no AVX2 lanes";
  }
#if DRUMIX_HAVE_LANES
  expect_model<NormalHooke, RollingNone>("hooke", false, false);
  expect_model<NormalHooke, RollingNone>("hooke, limit_force", true, false);
  expect_model<NormalHooke, RollingCdt>("hooke + cdt", false, false);
  expect_model<NormalHooke, RollingCdt>("hooke + cdt, torsion", true, true);
  expect_model<NormalHertz, RollingNone>("hertz", false, false);
  expect_model<NormalHertz, RollingCdt>("hertz + cdt", false, false);
  expect_model<NormalHertz, RollingCdt>("hertz + cdt, limit_force, torsion", true, true);
  expect_model<NormalHertz, RollingNone, CohesionSjkr>("hertz + sjkr", false, false);
  expect_model<NormalHertz, RollingCdt, CohesionSjkr>("hertz + cdt + sjkr, tangential_reduce",
                                                      false, false, true);
  expect_model<NormalHooke, RollingNone, CohesionSjkr>("hooke + sjkr, limit_force", true, false);
#endif
}

}  // namespace
}  // namespace contact
