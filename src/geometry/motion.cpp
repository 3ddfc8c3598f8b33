#include "geometry/motion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "geometry/aabb.h"

namespace geometry {

namespace {

// ∫ from start_time to t of the profile's speed, for t >= start_time.
double angle_since_start(const SpinProfile& s, double t) {
  const double dt = t - s.start_time;
  if (dt <= 0.0) return 0.0;
  if (s.ramp_time <= 0.0) return s.omega * dt;
  if (dt < s.ramp_time) return 0.5 * s.omega * dt * dt / s.ramp_time;
  return 0.5 * s.omega * s.ramp_time + s.omega * (dt - s.ramp_time);
}

}  // namespace

double SpinProfile::angular_speed(double t) const {
  const double dt = t - start_time;
  if (dt < 0.0) return 0.0;
  if (ramp_time <= 0.0 || dt >= ramp_time) return omega;
  return omega * dt / ramp_time;
}

double SpinProfile::angle(double t) const {
  // Measured from t = 0; for start_time >= 0 the subtrahend is exactly 0.
  return angle_since_start(*this, t) - angle_since_start(*this, 0.0);
}

Eigen::Matrix3d WallMotion::rotation(double t) const {
  if (is_static()) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle(t), axis).toRotationMatrix();
}

Pose WallMotion::pose(double t) const { return Pose{rotation(t), origin}; }

Vec3 WallMotion::to_body(const Vec3& world_point, double t) const {
  if (is_static()) return world_point;
  return pose(t).to_body(world_point);
}

Vec3 WallMotion::to_world(const Vec3& body_point, double t) const {
  if (is_static()) return body_point;
  return pose(t).to_world(body_point);
}

Vec3 WallMotion::rotate_to_world(const Vec3& body_vector, double t) const {
  return rotation(t) * body_vector;
}

Vec3 WallMotion::velocity_at(const Vec3& world_point, double t) const {
  return angular_speed(t) * axis.cross(world_point - origin);
}

double WallMotion::max_displacement(const Aabb& body_bounds, double t0, double t1) const {
  if (is_static() || body_bounds.is_empty()) return 0.0;
  const double turn = std::min(std::abs(angle(t1) - angle(t0)), 2.0);
  if (turn == 0.0) return 0.0;
  if (!body_bounds.is_bounded()) return std::numeric_limits<double>::infinity();
  // Distance from the axis is convex, so its maximum over the box is at a corner.
  double r_max = 0.0;
  for (int k = 0; k < 8; ++k) {
    const Vec3 d = body_bounds.corner(k) - origin;
    r_max = std::max(r_max, (d - d.dot(axis) * axis).norm());
  }
  return turn * r_max;
}

}  // namespace geometry
