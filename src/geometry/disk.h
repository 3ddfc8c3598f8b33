#pragma once

#include <cmath>
#include <optional>

#include "geometry/closest_point.h"

namespace geometry {

// A flat two-sided disk [m]: centre, unit normal, radius. Drum end walls.
struct Disk {
  Vec3 center = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  // unit vector
  double radius = 0.0;
};

// The closest point of the disk, rim included, or nothing when p is farther than
// max_distance [m] or on the disk.
inline std::optional<ClosestPoint> closest_point(const Disk& disk, const Vec3& p,
                                                 double max_distance) noexcept {
  const Vec3 rel = p - disk.center;
  const double d = rel.dot(disk.normal);
  if (std::abs(d) > max_distance) return std::nullopt;
  Vec3 in_plane = rel - d * disk.normal;
  const double rho = in_plane.norm();
  if (rho > disk.radius) in_plane *= disk.radius / rho;
  const Vec3 point = disk.center + in_plane;
  const Vec3 diff = p - point;
  const double distance = diff.norm();
  if (distance > max_distance || distance == 0.0) return std::nullopt;
  return ClosestPoint{point, diff / distance, distance, false};
}

}  // namespace geometry
