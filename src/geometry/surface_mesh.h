#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "geometry/element.h"

namespace geometry {

// A triangle mesh to look at, not to collide with: points [m] and triangles as point indices.
struct SurfaceMesh {
  std::vector<Vec3> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// Appends a picture of the element's surface to `mesh`, in the element's body frame: a cylinder
// as `segments` quads between its end circles, a disk as a fan of `segments` triangles, a box as
// its 12 faces' triangles, a triangle as itself. A plane is unbounded and appends nothing.
// `segments` is at least 3.
void append_surface(const WallElement& element, int segments, SurfaceMesh& mesh);

}  // namespace geometry
