#include "geometry/triangle_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <unordered_map>
#include <utility>

#include "geometry/aabb.h"

namespace geometry {

namespace {

constexpr double kWeldTolerance = 1e-7;  // relative to the bounding-box diagonal

struct CellHash {
  std::size_t operator()(const std::array<std::int64_t, 3>& c) const {
    std::uint64_t h = 1469598103934665603ull;
    for (const std::int64_t x : c) h = (h ^ static_cast<std::uint64_t>(x)) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};

// Welds points closer than `tolerance` to the first such point seen; returns vertex ids.
class Welder {
 public:
  explicit Welder(double tolerance) : tolerance_(tolerance) {}

  int id(const Vec3& p) {
    const std::array<std::int64_t, 3> cell = cell_of(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
          if (it == cells_.end()) continue;
          for (const int v : it->second) {
            if ((positions_[static_cast<std::size_t>(v)] - p).norm() <= tolerance_) return v;
          }
        }
      }
    }
    const int v = static_cast<int>(positions_.size());
    positions_.push_back(p);
    cells_[cell].push_back(v);
    return v;
  }

  const Vec3& position(int v) const { return positions_[static_cast<std::size_t>(v)]; }
  std::size_t size() const { return positions_.size(); }

 private:
  std::array<std::int64_t, 3> cell_of(const Vec3& p) const {
    const double cell = tolerance_ > 0.0 ? tolerance_ : 1.0;
    return {static_cast<std::int64_t>(std::floor(p.x() / cell)),
            static_cast<std::int64_t>(std::floor(p.y() / cell)),
            static_cast<std::int64_t>(std::floor(p.z() / cell))};
  }

  double tolerance_;
  std::vector<Vec3> positions_;
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<int>, CellHash> cells_;
};

struct EdgeUse {
  int triangle;
  int local;  // edge k of that triangle: v[k] → v[(k+1)%3]
};

std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

// Unit vector in the triangle's plane, perpendicular to edge k, pointing away from the triangle.
Vec3 outward_of_edge(const Triangle& t, int k) {
  const Vec3& a = t.v[k];
  const Vec3& b = t.v[(k + 1) % 3];
  const Vec3& opposite = t.v[(k + 2) % 3];
  const Vec3 e = (b - a).normalized();
  const Vec3 w = a - opposite;
  return (w - w.dot(e) * e).normalized();
}

}  // namespace

std::vector<Triangle> build_mesh(std::vector<std::array<Vec3, 3>> triangles,
                                 double coplanar_angle_deg) {
  Aabb bounds;
  for (const auto& t : triangles) {
    for (const Vec3& v : t) bounds.expand(v);
  }
  if (bounds.is_empty()) return {};
  Welder welder(kWeldTolerance * (bounds.upper - bounds.lower).norm());

  std::vector<Triangle> mesh;
  std::vector<std::array<int, 3>> ids;
  mesh.reserve(triangles.size());
  ids.reserve(triangles.size());
  for (const auto& t : triangles) {
    const std::array<int, 3> id = {welder.id(t[0]), welder.id(t[1]), welder.id(t[2])};
    if (id[0] == id[1] || id[1] == id[2] || id[2] == id[0]) continue;
    Triangle tri;
    for (int k = 0; k < 3; ++k) tri.v[k] = welder.position(id[static_cast<std::size_t>(k)]);
    if ((tri.v[1] - tri.v[0]).cross(tri.v[2] - tri.v[0]).norm() == 0.0) continue;
    tri.active_edges = 0;
    tri.active_vertices = 0;
    mesh.push_back(tri);
    ids.push_back(id);
  }

  std::unordered_map<std::uint64_t, std::vector<EdgeUse>> edges;
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = ids[t][static_cast<std::size_t>(k)];
      const int b = ids[t][static_cast<std::size_t>((k + 1) % 3)];
      edges[edge_key(a, b)].push_back({static_cast<int>(t), k});
    }
  }

  // Per edge: is it inside a flat patch (between two coplanar triangles)?
  const double cos_coplanar = std::cos(coplanar_angle_deg * std::numbers::pi / 180.0);
  std::unordered_map<std::uint64_t, bool> flat_edge;
  for (const auto& [key, uses] : edges) {
    // Uses were appended in triangle order, so uses[0] has the lowest index.
    Triangle& first = mesh[static_cast<std::size_t>(uses[0].triangle)];
    bool flat = false;
    if (uses.size() == 2) {
      Triangle& second = mesh[static_cast<std::size_t>(uses[1].triangle)];
      const Vec3 out_first = outward_of_edge(first, uses[0].local);
      const Vec3 out_second = outward_of_edge(second, uses[1].local);
      // Unfolded coplanar neighbours have opposite outward vectors; the angle between one and the
      // reverse of the other is the bend of the surface at the edge.
      flat = -out_first.dot(out_second) >= cos_coplanar;
      first.across_edge[uses[0].local] = out_second;
      second.across_edge[uses[1].local] = out_first;
    }
    if (flat) {
      first.seam_edges |= static_cast<std::uint8_t>(1u << uses[0].local);
    } else {
      first.active_edges |= static_cast<std::uint8_t>(1u << uses[0].local);
    }
    flat_edge[key] = flat;
  }

  // One-ring of each vertex: its triangles (ascending) and its neighbour vertices.
  std::vector<std::vector<int>> vertex_triangles(welder.size());
  std::vector<std::vector<int>> vertex_neighbours(welder.size());
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    for (std::size_t k = 0; k < 3; ++k) {
      const int v = ids[t][k];
      vertex_triangles[static_cast<std::size_t>(v)].push_back(static_cast<int>(t));
      for (std::size_t j = 1; j < 3; ++j) {
        auto& ring = vertex_neighbours[static_cast<std::size_t>(v)];
        const int w = ids[t][(k + j) % 3];
        if (std::find(ring.begin(), ring.end(), w) == ring.end()) ring.push_back(w);
      }
    }
  }
  for (std::size_t v = 0; v < welder.size(); ++v) {
    const auto& ring = vertex_neighbours[v];
    if (ring.empty()) continue;
    std::vector<std::pair<bool, int>> by_flatness;  // (flat, neighbour): non-flat ones first
    for (const int w : ring) {
      by_flatness.emplace_back(flat_edge.at(edge_key(static_cast<int>(v), w)), w);
    }
    const auto owner = static_cast<std::size_t>(vertex_triangles[v].front());
    const auto& own = ids[owner];
    const int k =
        static_cast<int>(std::find(own.begin(), own.end(), static_cast<int>(v)) - own.begin());
    Triangle& tri = mesh[owner];
    if (std::all_of(by_flatness.begin(), by_flatness.end(),
                    [](const auto& e) { return e.first; })) {
      tri.seam_vertices |= static_cast<std::uint8_t>(1u << k);
      continue;
    }
    tri.active_vertices |= static_cast<std::uint8_t>(1u << k);
    std::stable_sort(by_flatness.begin(), by_flatness.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    int filled = 0;
    for (const auto& [flat, w] : by_flatness) {
      if (w == own[static_cast<std::size_t>((k + 1) % 3)] ||
          w == own[static_cast<std::size_t>((k + 2) % 3)]) {
        continue;  // the triangle's own edges: already in its vertex-region test
      }
      if (filled == Triangle::kMaxVertexEdges) break;
      tri.vertex_edges[static_cast<std::size_t>(k)][static_cast<std::size_t>(filled++)] =
          (welder.position(w) - tri.v[k]).normalized();
    }
  }
  return mesh;
}

std::vector<std::uint32_t> flat_face_groups(const std::vector<Triangle>& triangles,
                                            double coplanar_angle_deg) {
  // Faces are grown across shared edges (vertices are welded by build_mesh, so shared corners are
  // equal) between triangles whose normals agree within the angle.
  std::vector<Vec3> normals;
  for (const auto& t : triangles)
    normals.push_back((t.v[1] - t.v[0]).cross(t.v[2] - t.v[0]).normalized());
  std::vector<std::uint32_t> parent(triangles.size());
  for (std::uint32_t k = 0; k < parent.size(); ++k) parent[k] = k;
  const auto root = [&](std::uint32_t k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  const auto key = [](const Vec3& a, const Vec3& b) {
    std::array<double, 6> k{a.x(), a.y(), a.z(), b.x(), b.y(), b.z()};
    if (std::lexicographical_compare(k.begin() + 3, k.end(), k.begin(), k.begin() + 3)) {
      std::rotate(k.begin(), k.begin() + 3, k.end());
    }
    return k;
  };
  std::map<std::array<double, 6>, std::uint32_t> first_on_edge;
  const double cos_limit = std::cos(coplanar_angle_deg * std::numbers::pi / 180.0);
  for (std::uint32_t k = 0; k < triangles.size(); ++k) {
    for (int e = 0; e < 3; ++e) {
      const auto [it, fresh] =
          first_on_edge.emplace(key(triangles[k].v[e], triangles[k].v[(e + 1) % 3]), k);
      if (!fresh && normals[it->second].dot(normals[k]) >= cos_limit) {
        parent[root(k)] = root(it->second);
      }
    }
  }
  std::map<std::uint32_t, std::uint32_t> group_of_root;
  std::vector<std::uint32_t> groups;
  groups.reserve(triangles.size());
  for (std::uint32_t k = 0; k < triangles.size(); ++k) {
    groups.push_back(
        group_of_root.emplace(root(k), static_cast<std::uint32_t>(group_of_root.size()))
            .first->second);
  }
  return groups;
}

}  // namespace geometry
