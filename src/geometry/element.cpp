#include "geometry/element.h"

#include <algorithm>
#include <cmath>

namespace geometry {

namespace {

constexpr double kTolerance = 1e-9;

// Half extents per coordinate of a circle of the given radius whose plane has unit normal n.
Vec3 circle_half_extents(const Vec3& n, double radius) {
  return radius * (Vec3::Ones() - n.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
}

Aabb bounds_of(const Plane& plane) {
  Aabb box = Aabb::everything();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(plane.normal[i]) == 1.0) {
      box.lower[i] = plane.point[i];
      box.upper[i] = plane.point[i];
    }
  }
  return box;
}

Aabb bounds_of(const Disk& disk) {
  return Aabb::around(disk.center, circle_half_extents(disk.normal, disk.radius));
}

Aabb bounds_of(const InnerCylinder& cyl) {
  const Vec3 half = circle_half_extents(cyl.axis, cyl.radius);
  Aabb box = Aabb::around(cyl.origin + cyl.s_min * cyl.axis, half);
  box.expand(Aabb::around(cyl.origin + cyl.s_max * cyl.axis, half));
  return box;
}

Aabb bounds_of(const OuterCylinder& rod) {
  const Vec3 half = circle_half_extents(rod.axis, rod.radius);
  Aabb box = Aabb::around(rod.origin + rod.s_min * rod.axis, half);
  box.expand(Aabb::around(rod.origin + rod.s_max * rod.axis, half));
  return box;
}

Aabb bounds_of(const OrientedBox& box) {
  return Aabb::around(box.center, box.axes.cwiseAbs() * box.half_extents);
}

Aabb bounds_of(const Triangle& tri) {
  Aabb box;
  for (const Vec3& v : tri.v) box.expand(v);
  return box;
}

bool parallel(const Vec3& a, const Vec3& b) { return a.cross(b).norm() <= kTolerance; }

// Distance of `point` from the motion's axis, compared with the length scale `size`.
bool on_axis(const Vec3& point, const WallMotion& motion, double size) {
  const Vec3 d = point - motion.origin;
  return (d - d.dot(motion.axis) * motion.axis).norm() <= kTolerance * std::max(size, 1e-300);
}

bool invariant(const Plane& plane, const WallMotion& motion) {
  return parallel(plane.normal, motion.axis);
}

bool invariant(const Disk& disk, const WallMotion& motion) {
  return parallel(disk.normal, motion.axis) && on_axis(disk.center, motion, disk.radius);
}

bool invariant(const InnerCylinder& cyl, const WallMotion& motion) {
  return parallel(cyl.axis, motion.axis) && on_axis(cyl.origin, motion, cyl.radius);
}

bool invariant(const OuterCylinder& rod, const WallMotion& motion) {
  return parallel(rod.axis, motion.axis) && on_axis(rod.origin, motion, rod.radius);
}

bool invariant(const OrientedBox&, const WallMotion&) { return false; }
bool invariant(const Triangle&, const WallMotion&) { return false; }

}  // namespace

Aabb body_bounds(const WallElement& element) {
  return std::visit([](const auto& e) { return bounds_of(e); }, element);
}

bool invariant_under(const WallElement& element, const WallMotion& motion) {
  if (motion.is_static()) return true;
  return std::visit([&](const auto& e) { return invariant(e, motion); }, element);
}

}  // namespace geometry
