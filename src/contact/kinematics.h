#pragma once

#include <cmath>
#include <optional>

#include "contact/pair_quantities.h"
#include "core/inline.h"
#include "core/lane_math.h"
#include "core/vec3.h"

namespace contact {

// What the contact models need of one sphere.
struct ParticleState {
  drumix::Vec3 position = drumix::Vec3::Zero();          // x [m]
  drumix::Vec3 velocity = drumix::Vec3::Zero();          // v [m/s]
  drumix::Vec3 angular_velocity = drumix::Vec3::Zero();  // ω [rad/s]
  double radius = 0.0;                                   // R [m]
};

// Geometry and relative motion of one contact, seen from particle i.
//
// Pair: n = (x_i − x_j)/|x_i − x_j| (from j to i), δ = R_i + R_j − |x_i − x_j|, v = v_i − v_j,
//   v_n = v·n (< 0 approaching), v_t = v − v_n n, v_tr = v_t + n × (c_i ω_i + c_j ω_j),
//   ω_r = ω_i − ω_j.
// Wall (j is the wall): n from the closest wall point p to the centre, δ = R_i − |x_i − p|,
//   v = v_i − v_wall(p), v_tr = v_t + c_i n × ω_i, c_j = 0, and ω_r = (c_i/r) ω_i with
//   r = R_i − δ = |x_i − p| (LIGGGHTS' w_r, read by the rolling models).
struct PairKinematics {
  drumix::Vec3 n = drumix::Vec3::UnitX();       // unit normal [-]
  double delta = 0.0;                           // δ, overlap [m], > 0
  double v_n = 0.0;                             // normal relative velocity [m/s]
  drumix::Vec3 v_tr = drumix::Vec3::Zero();     // tangential slip velocity [m/s]
  double c_i = 0.0;                             // lever arm R_i − δ/2 [m]
  double c_j = 0.0;                             // lever arm R_j − δ/2 [m] (0 for a wall)
  drumix::Vec3 omega_r = drumix::Vec3::Zero();  // relative angular velocity [rad/s]
};

#if DRUMIX_HAVE_LANES
// PairKinematics of four pairs, one per lane.
struct LanePairKinematics {
  drumix::lanes::Vec3 n;
  drumix::lanes::Real delta;
  drumix::lanes::Real v_n;
  drumix::lanes::Vec3 v_tr;
  drumix::lanes::Real c_i;
  drumix::lanes::Real c_j;
  drumix::lanes::Vec3 omega_r;
};
#endif

// PairKinematics of one contact (Real = double) or LanePairKinematics of four.
template <class Real>
struct PairKinematicsFor {
  using type = PairKinematics;
};
#if DRUMIX_HAVE_LANES
template <>
struct PairKinematicsFor<drumix::lanes::Real> {
  using type = LanePairKinematics;
};
#endif
template <class Real>
using PairKinematicsOf = typename PairKinematicsFor<Real>::type;

// Kinematics of the pair (i, j) from their centre difference d = x_i − x_j, r² = |d|², their radii,
// velocities and angular velocities, for an engine that has already tested the overlap
// (0 < r² < (R_i + R_j)²): of one pair (Real = double) or of four in lanes.
template <class Real>
DRUMIX_FORMULA PairKinematicsOf<Real> pair_kinematics_of(
    const drumix::lanes::Vec3Of<Real>& d, Real r_sq, Real radius_i, Real radius_j,
    const drumix::lanes::Vec3Of<Real>& velocity_i, const drumix::lanes::Vec3Of<Real>& velocity_j,
    const drumix::lanes::Vec3Of<Real>& omega_i,
    const drumix::lanes::Vec3Of<Real>& omega_j) noexcept {
  namespace lanes = drumix::lanes;
  using Vec = lanes::Vec3Of<Real>;
  const Real r = lanes::sqrt(r_sq);
  PairKinematicsOf<Real> k;
  k.n = d * Real(1.0 / r);
  k.delta = radius_i + radius_j - r;
  const Vec v = velocity_i - velocity_j;
  k.v_n = lanes::dot(v, k.n);
  k.c_i = lever_arm(radius_i, k.delta);
  k.c_j = lever_arm(radius_j, k.delta);
  // The lever-arm sum is evaluated first: Eigen's cross() of an unevaluated expression is not
  // inlined by GCC, which cost 7 % of the drum benchmark.
  const Vec surface_spin = k.c_i * omega_i + k.c_j * omega_j;
  k.v_tr = v - k.v_n * k.n + lanes::cross(k.n, surface_spin);
  k.omega_r = omega_i - omega_j;
  return k;
}

// Kinematics of the pair (i, j) from their centre difference d = x_i − x_j and r² = |d|².
DRUMIX_ALWAYS_INLINE PairKinematics pair_kinematics_at(const drumix::Vec3& d, double r_sq,
                                                       const ParticleState& i,
                                                       const ParticleState& j) noexcept {
  return pair_kinematics_of(d, r_sq, i.radius, j.radius, i.velocity, j.velocity, i.angular_velocity,
                            j.angular_velocity);
}

#if DRUMIX_HAVE_LANES
// pair_kinematics_at on four pairs (lane l equals the scalar result bit for bit). Each lane's
// pair must overlap.
DRUMIX_LANE_MATH LanePairKinematics pair_kinematics_lanes(
    const drumix::lanes::Vec3& d, drumix::lanes::Real r_sq, drumix::lanes::Real radius_i,
    drumix::lanes::Real radius_j, const drumix::lanes::Vec3& velocity_i,
    const drumix::lanes::Vec3& velocity_j, const drumix::lanes::Vec3& omega_i,
    const drumix::lanes::Vec3& omega_j) noexcept {
  return pair_kinematics_of(d, r_sq, radius_i, radius_j, velocity_i, velocity_j, omega_i, omega_j);
}
#endif

// Kinematics of the pair (i, j), or nothing when they do not overlap (δ <= 0) or their centres
// coincide (no normal defined).
DRUMIX_ALWAYS_INLINE std::optional<PairKinematics> pair_kinematics(
    const ParticleState& i, const ParticleState& j) noexcept {
  const drumix::Vec3 d = i.position - j.position;
  const double r_sq = d.squaredNorm();
  const double contact_distance = i.radius + j.radius;
  if (r_sq >= contact_distance * contact_distance || r_sq == 0.0) return std::nullopt;
  return pair_kinematics_at(d, r_sq, i, j);
}

// Kinematics of particle i against a wall along the unit normal `n` (from the wall to the
// centre) with overlap `delta` > 0 [m], the wall moving with `wall_velocity` [m/s] at the contact
// point. A centre that went through a thin solid wall has delta > R_i; the rolling models' r is
// then clamped to the lever arm.
DRUMIX_ALWAYS_INLINE PairKinematics
wall_kinematics_along(const ParticleState& i, const drumix::Vec3& n, double delta,
                      const drumix::Vec3& wall_velocity) noexcept {
  PairKinematics k;
  k.n = n;
  k.delta = delta;
  const drumix::Vec3 v = i.velocity - wall_velocity;
  k.v_n = v.dot(k.n);
  k.c_i = lever_arm(i.radius, k.delta);
  k.c_j = 0.0;
  // (Subexpressions evaluated one by one, so that GCC inlines Eigen's products and cross into
  // the wall loops: the same arithmetic, element by element.)
  const drumix::Vec3 v_normal = k.v_n * k.n;
  const drumix::Vec3 spin = k.n.cross(i.angular_velocity);
  const drumix::Vec3 v_sliding = v - v_normal;
  k.v_tr = v_sliding + k.c_i * spin;
  const double r = i.radius - delta;
  k.omega_r = (r > 0.0 ? k.c_i / r : 1.0) * i.angular_velocity;
  return k;
}

// Kinematics of particle i against a wall whose closest point to the centre is `wall_point` [m],
// moving there with `wall_velocity` [m/s]; nothing when not overlapping or when the centre lies
// on the wall.
DRUMIX_ALWAYS_INLINE std::optional<PairKinematics> wall_kinematics(
    const ParticleState& i, const drumix::Vec3& wall_point,
    const drumix::Vec3& wall_velocity) noexcept {
  const drumix::Vec3 d = i.position - wall_point;
  const double r_sq = d.squaredNorm();
  if (r_sq >= i.radius * i.radius || r_sq == 0.0) return std::nullopt;
  const double r = std::sqrt(r_sq);
  return wall_kinematics_along(i, d * (1.0 / r), i.radius - r, wall_velocity);
}

}  // namespace contact
