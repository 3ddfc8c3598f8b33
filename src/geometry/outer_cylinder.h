#pragma once

#include <cmath>
#include <optional>

#include "geometry/closest_point.h"

namespace geometry {

// The outer surface of a solid circular rod [m], particles outside: a mixer's central shaft. The
// axis runs through `origin` along the unit vector `axis`; the surface spans axial coordinates
// s = (x − origin)·axis in [s_min, s_max]. Its end faces are not walls: a shaft runs from end
// plate to end plate.
struct OuterCylinder {
  Vec3 origin = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();  // unit vector
  double radius = 0.0;
  double s_min = 0.0;
  double s_max = 0.0;
};

// The surface point radially inward from p (outward when p is inside the rod, which is then
// reported as inside with the outward normal, as for a box). Nothing when p's axial coordinate lies
// outside [s_min, s_max], p is on the axis or on the surface, or farther than max_distance [m].
inline std::optional<ClosestPoint> closest_point(const OuterCylinder& rod, const Vec3& p,
                                                 double max_distance) noexcept {
  const Vec3 rel = p - rod.origin;
  const double s = rel.dot(rod.axis);
  if (s < rod.s_min || s > rod.s_max) return std::nullopt;
  const Vec3 radial = rel - s * rod.axis;
  const double rho = radial.norm();
  const double distance = std::abs(rho - rod.radius);
  if (rho == 0.0 || distance == 0.0) return std::nullopt;
  const bool inside = rho < rod.radius;
  if (!inside && distance > max_distance) return std::nullopt;
  const Vec3 outward = radial / rho;
  return ClosestPoint{rod.origin + s * rod.axis + rod.radius * outward, outward, distance, inside};
}

}  // namespace geometry
