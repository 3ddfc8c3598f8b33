#pragma once

#include <cmath>
#include <optional>

#include <Eigen/Core>

#include "geometry/closest_point.h"

namespace geometry {

// A solid box [m], particles outside: paddles, shafts, splitters. Column i of `axes` is the unit
// direction of the box's local axis i; `half_extents` are the half side lengths along them.
struct OrientedBox {
  Vec3 center = Vec3::Zero();
  Vec3 half_extents = Vec3::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // orthonormal columns
};

// The closest point of the box's surface. For p outside: normal from that point to p. For p
// inside: the nearest face point, the face's outward normal and inside = true, whatever
// max_distance (such a centre always overlaps). Nothing when p is on the surface or, outside,
// farther than max_distance [m].
inline std::optional<ClosestPoint> closest_point(const OrientedBox& box, const Vec3& p,
                                                 double max_distance) noexcept {
  const Vec3 local = box.axes.transpose() * (p - box.center);
  const Vec3 clamped = local.cwiseMax(-box.half_extents).cwiseMin(box.half_extents);
  if (clamped != local) {
    const Vec3 point = box.center + box.axes * clamped;
    const Vec3 diff = p - point;
    const double distance = diff.norm();
    if (distance > max_distance || distance == 0.0) return std::nullopt;
    return ClosestPoint{point, diff / distance, distance, false};
  }
  int face = 0;
  double depth = box.half_extents[0] - std::abs(local[0]);
  for (int i = 1; i < 3; ++i) {
    const double d = box.half_extents[i] - std::abs(local[i]);
    if (d < depth) {
      depth = d;
      face = i;
    }
  }
  if (depth <= 0.0) return std::nullopt;
  const double side = local[face] < 0.0 ? -1.0 : 1.0;
  Vec3 on_face = local;
  on_face[face] = side * box.half_extents[face];
  return ClosestPoint{box.center + box.axes * on_face, side * box.axes.col(face), depth, true};
}

}  // namespace geometry
