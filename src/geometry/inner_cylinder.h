#pragma once

#include <cmath>
#include <optional>

#include "geometry/closest_point.h"

namespace geometry {

// The inner surface of a circular cylinder [m], particles inside: the drum mantle. The axis runs
// through `origin` along the unit vector `axis`; the surface spans axial coordinates
// s = (x − origin)·axis in [s_min, s_max].
struct InnerCylinder {
  Vec3 origin = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();  // unit vector
  double radius = 0.0;
  double s_min = 0.0;
  double s_max = 0.0;
};

// The surface point radially outward from p (inward from p when p is outside the radius). The
// normal points from that point to p: towards the axis for centres inside. Nothing when p's axial
// coordinate lies outside [s_min, s_max], p is on the axis or on the surface, or farther than
// max_distance [m].
inline std::optional<ClosestPoint> closest_point(const InnerCylinder& cyl, const Vec3& p,
                                                 double max_distance) noexcept {
  const Vec3 rel = p - cyl.origin;
  const double s = rel.dot(cyl.axis);
  if (s < cyl.s_min || s > cyl.s_max) return std::nullopt;
  const Vec3 radial = rel - s * cyl.axis;
  const double rho = radial.norm();
  const double distance = std::abs(cyl.radius - rho);
  if (rho == 0.0 || distance > max_distance || distance == 0.0) return std::nullopt;
  const Vec3 outward = radial / rho;
  return ClosestPoint{cyl.origin + s * cyl.axis + cyl.radius * outward,
                      rho < cyl.radius ? Vec3(-outward) : outward, distance, false};
}

}  // namespace geometry
