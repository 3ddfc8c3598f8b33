#include "geometry/distance_bound.h"

namespace geometry {

DistanceBound distance_bound(const WallElement& element) {
  DistanceBound bound;
  const auto* tri = std::get_if<Triangle>(&element);
  if (!tri) return bound;
  const Vec3 n = (tri->v[1] - tri->v[0]).cross(tri->v[2] - tri->v[0]);
  if (!(n.norm() > 0.0)) return bound;  // degenerate: the exact query rejects it anyway
  const Vec3 unit = n.normalized();
  bound.normal[0] = unit;
  bound.offset[0] = unit.dot(tri->v[0]);
  for (int k = 0; k < 3; ++k) {
    const Vec3& a = tri->v[k];
    const Vec3& b = tri->v[(k + 1) % 3];
    // In the plane, perpendicular to the edge, towards the opposite vertex.
    Vec3 inward = unit.cross(b - a).normalized();
    if (inward.dot(tri->v[(k + 2) % 3] - a) < 0.0) inward = -inward;
    bound.normal[static_cast<std::size_t>(k) + 1] = inward;
    bound.offset[static_cast<std::size_t>(k) + 1] = inward.dot(a);
  }
  return bound;
}

}  // namespace geometry
