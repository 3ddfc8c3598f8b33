#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/vec3.h"
#include "geometry/triangle.h"

namespace geometry {

// Builds a wall mesh from loose triangles [m] (e.g. read_stl's). Vertices closer than 1e-7 of the
// mesh's bounding-box diagonal are welded (shared vertices become bit-identical); triangles left
// without area are dropped, the others keep their order. Then, from the connectivity:
// - an edge between two triangles whose planes differ by at most coplanar_angle_deg [deg] is
//   inactive on both; one between two other triangles is active on the lower index only, a
//   boundary edge is active; an edge of three or more triangles is active on the lowest only;
// - a vertex is inactive on every triangle when all its edges lie between coplanar triangles
//   (inside a flat patch), else active on its lowest-index triangle only;
// - the lower-index triangle of each flat edge, and the lowest of each flat vertex, gets the seam
//   bit, so a centre exactly over them still gets one contact;
// - Triangle::across_edge and Triangle::vertex_edges are filled so that edge and vertex contacts
//   count only in their Voronoi regions.
// A sphere touching a flat triangulated patch, a convex edge or a convex corner so gets exactly
// one contact. Winding need not be consistent. Vertices with more than 6 edges keep only 6 of
// them for the vertex test (non-coplanar ones first), which may let a rare corner contact through.
std::vector<Triangle> build_mesh(std::vector<std::array<Vec3, 3>> triangles,
                                 double coplanar_angle_deg = 1.0);

// For each triangle of a built mesh, the index (0, 1, ...) of its flat face: triangles joined
// through shared edges whose planes differ by at most coplanar_angle_deg. Walls use it as the
// contact-history key, so a bead sliding across a flat triangulated wall keeps its tangential
// spring (LIGGGHTS copies the history between coplanar faces).
std::vector<std::uint32_t> flat_face_groups(const std::vector<Triangle>& triangles,
                                            double coplanar_angle_deg = 1.0);

}  // namespace geometry
