#pragma once

#include <limits>

#include "core/vec3.h"
#include "geometry/motion.h"

namespace geometry {

// An axis-aligned box [m]. Components may be infinite, for unbounded primitives (planes). The
// empty box has lower = +∞ and upper = −∞, so expanding it by a point gives that point.
struct Aabb {
  Vec3 lower = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 upper = Vec3::Constant(-std::numeric_limits<double>::infinity());

  static Aabb empty() { return Aabb{}; }
  static Aabb everything() {
    const double inf = std::numeric_limits<double>::infinity();
    return Aabb{Vec3::Constant(-inf), Vec3::Constant(inf)};
  }
  static Aabb around(const Vec3& center, const Vec3& half_extents) {
    return Aabb{center - half_extents, center + half_extents};
  }

  bool is_empty() const { return (lower.array() > upper.array()).any(); }
  // True when not empty and every bound is finite.
  bool is_bounded() const { return !is_empty() && lower.allFinite() && upper.allFinite(); }

  void expand(const Vec3& p) {
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  void expand(const Aabb& other) {
    lower = lower.cwiseMin(other.lower);
    upper = upper.cwiseMax(other.upper);
  }
  // Grown by `margin` [m] on every side.
  Aabb inflated(double margin) const {
    return Aabb{lower - Vec3::Constant(margin), upper + Vec3::Constant(margin)};
  }

  bool contains(const Vec3& p) const {
    return (p.array() >= lower.array()).all() && (p.array() <= upper.array()).all();
  }
  // Closed boxes: touching counts as overlapping.
  bool overlaps(const Aabb& other) const {
    return (lower.array() <= other.upper.array()).all() &&
           (other.lower.array() <= upper.array()).all();
  }

  // Corner k (0..7): bit 0 picks x from upper, bit 1 y, bit 2 z.
  Vec3 corner(int k) const {
    return Vec3((k & 1) ? upper.x() : lower.x(), (k & 2) ? upper.y() : lower.y(),
                (k & 4) ? upper.z() : lower.z());
  }
};

// World-frame AABB of the body-frame box `body` carried by `pose`: the tight box around the
// rotated box. An unbounded box comes back as everything() unless the rotation is the identity.
Aabb transformed(const Aabb& body, const Pose& pose);
// The same at time t [s].
Aabb transformed(const Aabb& body, const WallMotion& motion, double t);

}  // namespace geometry
