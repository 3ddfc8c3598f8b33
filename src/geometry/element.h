#pragma once

#include <optional>
#include <variant>

#include "geometry/aabb.h"
#include "geometry/closest_point.h"
#include "geometry/disk.h"
#include "geometry/inner_cylinder.h"
#include "geometry/motion.h"
#include "geometry/oriented_box.h"
#include "geometry/outer_cylinder.h"
#include "geometry/plane.h"
#include "geometry/triangle.h"

namespace geometry {

// One rigid wall element, given in its wall's body frame [m].
using WallElement = std::variant<Plane, Disk, InnerCylinder, OuterCylinder, OrientedBox, Triangle>;

// The element's closest point to p (body frame), or nothing; see each primitive's header.
inline std::optional<ClosestPoint> closest_point(const WallElement& element, const Vec3& p,
                                                 double max_distance) noexcept {
  return std::visit([&](const auto& e) { return closest_point(e, p, max_distance); }, element);
}

// Tight body-frame bounds of the element's surface [m]; unbounded directions are infinite (a
// plane is bounded only along its normal, and only when that is a coordinate axis).
Aabb body_bounds(const WallElement& element);

// True when some point of the element's surface lies within `max_distance` of p, whatever its
// edges and vertices' activation: a neighbour-list test. A sphere near a flat mesh seam must list
// both triangles, since which one gives the contact changes as it moves.
inline bool within_reach(const WallElement& element, const Vec3& p, double max_distance) noexcept {
  if (const auto* tri = std::get_if<Triangle>(&element)) {
    return (p - closest_feature(*tri, p).point).squaredNorm() <= max_distance * max_distance;
  }
  return closest_point(element, p, max_distance).has_value();
}

// True when rotating the element about the motion's axis leaves its surface unchanged (up to a
// relative tolerance of 1e-9): a static motion, an Inner- or OuterCylinder on the axis, a Disk
// centred on and perpendicular to it, a Plane perpendicular to it. Neighbour lists of such walls
// never go stale.
bool invariant_under(const WallElement& element, const WallMotion& motion);

}  // namespace geometry
