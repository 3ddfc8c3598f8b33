#include "geometry/aabb.h"

namespace geometry {

Aabb transformed(const Aabb& body, const Pose& pose) {
  if (body.is_empty() || pose.rotation == Eigen::Matrix3d::Identity()) return body;
  if (!body.is_bounded()) return Aabb::everything();
  // Arvo: the half extents of a rotated box are |R| times the body half extents.
  const Vec3 center = 0.5 * (body.lower + body.upper);
  const Vec3 half = 0.5 * (body.upper - body.lower);
  const Vec3 world_half = pose.rotation.cwiseAbs() * half;
  return Aabb::around(pose.to_world(center), world_half);
}

Aabb transformed(const Aabb& body, const WallMotion& motion, double t) {
  return transformed(body, motion.pose(t));
}

}  // namespace geometry
