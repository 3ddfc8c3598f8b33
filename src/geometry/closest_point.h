#pragma once

#include "core/vec3.h"

namespace geometry {

using drumix::Vec3;

// Result of a closest-point query of a sphere centre p against one wall element, in the frame the
// element is given in.
struct ClosestPoint {
  Vec3 point = Vec3::Zero();    // the closest wall point [m]
  Vec3 normal = Vec3::UnitX();  // unit vector from the wall point towards p; for a centre
                                // inside a solid element, the element's outward normal
  double distance = 0.0;        // |p − point| [m], > 0
  bool inside = false;          // p lies inside a solid element (OrientedBox)
};

// Overlap δ [m] of a sphere of radius [m] with the wall: R − distance, or R + distance when the
// centre is inside a solid element (contact-models.md §0: δ = R_i − distance for walls).
inline double overlap(const ClosestPoint& c, double radius) {
  return c.inside ? radius + c.distance : radius - c.distance;
}

}  // namespace geometry
