#pragma once

#include <cmath>
#include <optional>

#include "geometry/closest_point.h"

namespace geometry {

// An infinite two-sided plane through `point` with unit `normal` [m].
struct Plane {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  // unit vector
};

// The foot of the perpendicular from p, or nothing when p is farther than max_distance [m] or on
// the plane.
inline std::optional<ClosestPoint> closest_point(const Plane& plane, const Vec3& p,
                                                 double max_distance) noexcept {
  const double d = (p - plane.point).dot(plane.normal);
  const double distance = std::abs(d);
  if (distance > max_distance || distance == 0.0) return std::nullopt;
  return ClosestPoint{p - d * plane.normal, d > 0.0 ? plane.normal : Vec3(-plane.normal), distance,
                      false};
}

}  // namespace geometry
