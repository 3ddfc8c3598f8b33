#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>

#include "geometry/closest_point.h"

namespace geometry {

// One two-sided triangle of a wall mesh [m], with the flags that keep a mesh from counting a
// contact twice (contact-models.md §6). Edge k runs v[k] → v[(k+1)%3].
//
// A contact whose closest point lies on edge k counts only if bit k of active_edges is set and p
// lies on the far side of the neighbour across that edge: (p − q)·across_edge[k] >= 0. A contact
// on vertex k counts only if bit k of active_vertices is set and (p − v[k])·d <= 0 for every
// direction d of vertex_edges[k]. These two tests put the closest point in the Voronoi region of
// the edge or vertex of the whole surface, so a sphere over a face near a convex edge or corner
// gets only its face contact. Zero vectors impose nothing.
//
// Inside a flat patch, a centre right over an inactive edge or vertex would find it closest on
// every triangle around it and get no contact at all. The one triangle with bit k of seam_edges
// (seam_vertices) set keeps such a contact when p projects onto the edge (vertex) to within 1e-12
// of the triangle's size. build_mesh (triangle_mesh.h) fills all of this from the connectivity.
struct Triangle {
  static constexpr int kMaxVertexEdges = 4;

  Vec3 v[3] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  std::uint8_t active_edges = 0b111;     // bit k: edge v[k] → v[(k+1)%3]
  std::uint8_t active_vertices = 0b111;  // bit k: vertex v[k]
  std::uint8_t seam_edges = 0;           // bit k: inactive edge k closed by this triangle
  std::uint8_t seam_vertices = 0;        // bit k: inactive vertex k closed by this triangle
  // Unit vector in the plane of the neighbour across edge k, perpendicular to the edge, pointing
  // away from that neighbour; zero for a boundary edge.
  Vec3 across_edge[3] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  // Unit directions from v[k] along further edges of its one-ring, beyond this triangle's own two;
  // zero where unused.
  using VertexEdges = std::array<Vec3, kMaxVertexEdges>;
  std::array<VertexEdges, 3> vertex_edges = no_vertex_edges();

  static std::array<VertexEdges, 3> no_vertex_edges() {
    std::array<VertexEdges, 3> edges;
    for (auto& ring : edges) {
      for (auto& d : ring) d.setZero();
    }
    return edges;
  }
};

// Where on a triangle a closest point lies (Ericson, Real-Time Collision Detection §5.1.5).
enum class TriangleFeature : std::uint8_t {
  kFace,
  kEdge0,  // v0 → v1
  kEdge1,  // v1 → v2
  kEdge2,  // v2 → v0
  kVertex0,
  kVertex1,
  kVertex2,
};

struct TrianglePoint {
  Vec3 point;
  TriangleFeature feature;
};

// The closest point of the (non-degenerate) triangle to p, and the feature it lies on.
inline TrianglePoint closest_feature(const Triangle& tri, const Vec3& p) noexcept {
  const Vec3& a = tri.v[0];
  const Vec3& b = tri.v[1];
  const Vec3& c = tri.v[2];
  const Vec3 ab = b - a;
  const Vec3 ac = c - a;
  const Vec3 ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, TriangleFeature::kVertex0};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, TriangleFeature::kVertex1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    return {a + (d1 / (d1 - d3)) * ab, TriangleFeature::kEdge0};
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, TriangleFeature::kVertex2};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    return {a + (d2 / (d2 - d6)) * ac, TriangleFeature::kEdge2};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), TriangleFeature::kEdge1};
  }
  const double denom = 1.0 / (va + vb + vc);
  return {a + ab * (vb * denom) + ac * (vc * denom), TriangleFeature::kFace};
}

// The closest point of the triangle to p, or nothing when p is farther than max_distance [m], on
// the triangle, or when the closest point lies on an edge or vertex that does not count (see
// Triangle).
inline std::optional<ClosestPoint> closest_point(const Triangle& tri, const Vec3& p,
                                                 double max_distance) noexcept {
  // Relative slack on the Voronoi tests: at an exact tie a contact is kept twice, never lost.
  constexpr double kSlack = 1e-12;
  constexpr double kSeam = 1e-12;
  const Vec3 n = (tri.v[1] - tri.v[0]).cross(tri.v[2] - tri.v[0]);
  const double n_norm = n.norm();
  if (n_norm == 0.0 || std::abs((p - tri.v[0]).dot(n)) > max_distance * n_norm) {
    return std::nullopt;
  }
  const TrianglePoint found = closest_feature(tri, p);
  const Vec3 diff = p - found.point;
  const double distance = diff.norm();
  if (distance > max_distance || distance == 0.0) return std::nullopt;
  // p lies over the closest point: its offset in the triangle's plane is (nearly) nil.
  const auto on_seam = [&] {
    const double along_normal = diff.dot(n) / n_norm;
    const double in_plane2 = std::max(0.0, distance * distance - along_normal * along_normal);
    return in_plane2 <= kSeam * kSeam * n_norm;  // n_norm ~ size²
  };
  const auto f = static_cast<int>(found.feature);
  if (found.feature >= TriangleFeature::kVertex0) {
    const int k = f - static_cast<int>(TriangleFeature::kVertex0);
    if (!(tri.active_vertices & (1u << k))) {
      if (!(tri.seam_vertices & (1u << k)) || !on_seam()) return std::nullopt;
    } else {
      for (const Vec3& d : tri.vertex_edges[k]) {
        if (diff.dot(d) > kSlack * distance) return std::nullopt;
      }
    }
  } else if (found.feature != TriangleFeature::kFace) {
    const int k = f - static_cast<int>(TriangleFeature::kEdge0);
    if (!(tri.active_edges & (1u << k))) {
      if (!(tri.seam_edges & (1u << k)) || !on_seam()) return std::nullopt;
    } else if (diff.dot(tri.across_edge[k]) < -kSlack * distance) {
      return std::nullopt;
    }
  }
  return ClosestPoint{found.point, diff / distance, distance, false};
}

}  // namespace geometry
