#include "geometry/surface_mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace geometry {

namespace {

// Two unit vectors that make a right-handed frame with the unit vector `axis`.
std::pair<Vec3, Vec3> perpendicular_pair(const Vec3& axis) {
  const Vec3 helper = std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = axis.cross(helper).normalized();
  return {u, axis.cross(u)};
}

std::uint32_t add_point(SurfaceMesh& mesh, const Vec3& p) {
  mesh.points.push_back(p);
  return static_cast<std::uint32_t>(mesh.points.size() - 1);
}

// The circle of `radius` about `centre` in the plane normal to `axis`, as `segments` new points;
// returns the index of the first.
std::uint32_t add_circle(SurfaceMesh& mesh, const Vec3& centre, const Vec3& axis, double radius,
                         int segments) {
  const auto [u, w] = perpendicular_pair(axis);
  const auto first = static_cast<std::uint32_t>(mesh.points.size());
  for (int k = 0; k < segments; ++k) {
    const double a = 2.0 * std::numbers::pi * k / segments;
    mesh.points.push_back(centre + radius * (std::cos(a) * u + std::sin(a) * w));
  }
  return first;
}

void add_mantle(SurfaceMesh& mesh, const Vec3& origin, const Vec3& axis, double radius,
                double s_min, double s_max, int segments) {
  const std::uint32_t low = add_circle(mesh, origin + s_min * axis, axis, radius, segments);
  const std::uint32_t high = add_circle(mesh, origin + s_max * axis, axis, radius, segments);
  const auto n = static_cast<std::uint32_t>(segments);
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t next = (k + 1) % n;
    mesh.triangles.push_back({low + k, low + next, high + next});
    mesh.triangles.push_back({low + k, high + next, high + k});
  }
}

}  // namespace

void append_surface(const WallElement& element, int segments, SurfaceMesh& mesh) {
  segments = std::max(segments, 3);
  if (const auto* cylinder = std::get_if<InnerCylinder>(&element)) {
    add_mantle(mesh, cylinder->origin, cylinder->axis, cylinder->radius, cylinder->s_min,
               cylinder->s_max, segments);
  } else if (const auto* rod = std::get_if<OuterCylinder>(&element)) {
    add_mantle(mesh, rod->origin, rod->axis, rod->radius, rod->s_min, rod->s_max, segments);
  } else if (const auto* disk = std::get_if<Disk>(&element)) {
    const std::uint32_t centre = add_point(mesh, disk->center);
    const std::uint32_t rim = add_circle(mesh, disk->center, disk->normal, disk->radius, segments);
    const auto n = static_cast<std::uint32_t>(segments);
    for (std::uint32_t k = 0; k < n; ++k) {
      mesh.triangles.push_back({centre, rim + k, rim + (k + 1) % n});
    }
  } else if (const auto* box = std::get_if<OrientedBox>(&element)) {
    // Corner c has sign bit i set for +half_extents[i] along axis i.
    const auto first = static_cast<std::uint32_t>(mesh.points.size());
    for (int c = 0; c < 8; ++c) {
      Vec3 p = box->center;
      for (int i = 0; i < 3; ++i) {
        p += ((c >> i) & 1 ? 1.0 : -1.0) * box->half_extents[i] * box->axes.col(i);
      }
      mesh.points.push_back(p);
    }
    // Each face: its four corners in order around it, as two triangles.
    // Each counter-clockwise seen from outside, so that the triangles' normals point outward.
    static constexpr std::uint32_t kFaces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                                   {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (const auto& f : kFaces) {
      mesh.triangles.push_back({first + f[0], first + f[1], first + f[2]});
      mesh.triangles.push_back({first + f[0], first + f[2], first + f[3]});
    }
  } else if (const auto* triangle = std::get_if<Triangle>(&element)) {
    const std::uint32_t a = add_point(mesh, triangle->v[0]);
    const std::uint32_t b = add_point(mesh, triangle->v[1]);
    const std::uint32_t c = add_point(mesh, triangle->v[2]);
    mesh.triangles.push_back({a, b, c});
  }
  // A Plane: unbounded, nothing to draw.
}

}  // namespace geometry
