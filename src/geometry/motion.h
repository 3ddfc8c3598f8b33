#pragma once

#include <Eigen/Core>

#include "core/vec3.h"

namespace geometry {

using drumix::Vec3;

struct Aabb;

// Angular speed of a wall over time [rad/s]: 0 for t < start_time, rising linearly to `omega`
// over `ramp_time` (a step when ramp_time == 0), then constant. Times in s. The sign of `omega`
// gives the sense of rotation about the wall's axis (right-handed).
struct SpinProfile {
  double start_time = 0.0;  // [s]
  double ramp_time = 0.0;   // [s], >= 0
  double omega = 0.0;       // [rad/s]

  // Ω(t) [rad/s].
  double angular_speed(double t) const;
  // θ(t) = ∫₀ᵗ Ω dt' [rad], in closed form: the pose is a pure function of time, so a resumed run
  // sees bit-identical wall positions.
  double angle(double t) const;
};

// A rigid pose at one instant: world = origin + rotation · (body − origin). Cache one per step
// rather than calling WallMotion::rotation for every contact.
struct Pose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 origin = Vec3::Zero();  // a point of the rotation axis [m]

  Vec3 to_body(const Vec3& world_point) const {
    return origin + rotation.transpose() * (world_point - origin);
  }
  Vec3 to_world(const Vec3& body_point) const { return origin + rotation * (body_point - origin); }
};

// How a rigid wall moves: static, or rotating about the line through `origin` along `axis`
// (unit vector) with the speed profile `spin`. Body and world (drum) frames coincide at t = 0.
// Positions in m, times in s.
struct WallMotion {
  Vec3 origin = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();  // unit vector
  SpinProfile spin;

  // True when the wall never moves (omega == 0).
  bool is_static() const { return spin.omega == 0.0; }
  double angular_speed(double t) const { return spin.angular_speed(t); }
  double angle(double t) const { return spin.angle(t); }

  // Rotation by angle(t) about `axis`, right-handed: body → world for vectors.
  Eigen::Matrix3d rotation(double t) const;
  Pose pose(double t) const;

  Vec3 to_body(const Vec3& world_point, double t) const;
  Vec3 to_world(const Vec3& body_point, double t) const;
  Vec3 rotate_to_world(const Vec3& body_vector, double t) const;

  // Velocity [m/s] of the wall point at `world_point`: Ω(t) axis × (p − origin). This is v_wall
  // at the closest point of a contact, as LIGGGHTS computes it for fix move/mesh rotate.
  Vec3 velocity_at(const Vec3& world_point, double t) const;

  // An upper bound [m] on how far any point inside `body_bounds` moves between t0 and t1:
  // min(|θ(t1) − θ(t0)|, 2) × (largest distance of the bounds' corners from the axis); the arc
  // r|Δθ| and the diameter 2r both bound the chord. 0 for a static wall or no rotation; infinite
  // for unbounded bounds that rotate.
  double max_displacement(const Aabb& body_bounds, double t0, double t1) const;
};

}  // namespace geometry
