#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "core/vec3.h"
#include "geometry/closest_point.h"
#include "geometry/element.h"

namespace geometry {

// A cheap lower bound of the distance from a point to a wall element [m], so that the contact
// loops skip the exact closest-point query (Voronoi regions, edge and vertex flags: a handful of
// unpredictable branches) for the many listed candidates a bead is not touching. A bead near a
// meshed drum lists five triangles or so, and touches one.
//
// For a triangle: the triangle lies in its plane and, within it, on the inner side of each of
// its three edges, so it lies inside the half-plane bounded by any one edge; the distance to a
// half-plane is that to the plane and that to the edge's side, in quadrature (the two directions
// are orthogonal). The bound is the largest such distance. Other elements get no bound (zero):
// their exact queries are cheap.
struct DistanceBound {
  // [0]: the unit normal of the plane; [1..3]: the unit inward normals of the edges, in the plane.
  std::array<Vec3, 4> normal = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  // normal[k]·x for x on the plane ([0]) or on edge k ([1..3]).
  std::array<double, 4> offset = {0.0, 0.0, 0.0, 0.0};

  // True for the elements without a bound (all but non-degenerate triangles): zero everywhere.
  bool none() const noexcept { return normal[0].isZero(); }

  // p's signed distance from the plane [m], and how far outside the triangle its projection
  // onto the plane lies, by the farthest edge (0 when inside) [m].
  struct Parts {
    double across = 0.0;
    double outside = 0.0;
  };
  Parts parts(const Vec3& p) const noexcept {
    Parts out;
    out.across = normal[0].dot(p) - offset[0];
    for (int k = 1; k < 4; ++k) out.outside = std::max(out.outside, offset[k] - normal[k].dot(p));
    return out;
  }

  // The bound's square, for point p [m²].
  double squared(const Vec3& p) const noexcept { return squared(parts(p)); }
  // The same from p's parts(p).
  static double squared(const Parts& d) noexcept {
    return d.across * d.across + d.outside * d.outside;
  }

  // The triangle's closest point to p when p projects onto its face (inside all three edges),
  // where the bound is the distance itself: the point is that projection, with none of the
  // exact query's Voronoi tests, and no read of the triangle (whose edge and vertex data a
  // face contact does not need). Returns false when p projects outside, or for an element
  // without a bound (the exact query decides then); else true, with `contact` set when the
  // face lies within max_distance of p and p is not on it. Two triangles of a flat seam may both
  // find p over their faces at a tie: the engine keeps one contact per history group, which such
  // triangles share.
  bool face_point(const Vec3& p, double max_distance,
                  std::optional<ClosestPoint>& contact) const noexcept {
    if (none()) return false;
    const Parts d = parts(p);
    if (d.outside > 0.0) return false;
    const double distance = std::abs(d.across);
    contact.reset();
    if (distance > max_distance || distance == 0.0) return true;
    const Vec3 unit = d.across > 0.0 ? normal[0] : Vec3(-normal[0]);
    contact = ClosestPoint{p - d.across * normal[0], unit, distance, false};
    return true;
  }

  // True when p is certainly farther than `distance` from the element. The bound is computed in
  // floating point with other roundings than the exact query, so it rejects only beyond a margin
  // (relative 1e-9, absolute 1e-12 m) far wider than either's rounding: it never drops a contact
  // the exact query would find.
  bool beyond(const Vec3& p, double distance) const noexcept { return beyond(parts(p), distance); }
  // The same from p's parts(p).
  static bool beyond(const Parts& d, double distance) noexcept {
    const double reach = distance * (1.0 + 1e-9) + 1e-12;
    return squared(d) > reach * reach;
  }
};

// The element's bound; none (every point at bound zero) for all but non-degenerate triangles.
DistanceBound distance_bound(const WallElement& element);

}  // namespace geometry
