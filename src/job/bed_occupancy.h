#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/vec3.h"

namespace job {

// Beads already placed, hashed on a grid of cells at least as large as two radii plus a gap, so
// that a clearance test looks at the 27 cells around a point only. Used by the fillers to keep a
// new bead clear of the beads already in.
class BedOccupancy {
 public:
  explicit BedOccupancy(double cell) : cell_(cell) {}

  void add(const drumix::Vec3& centre, double radius) {
    cells_[key(cell_of(centre))].push_back({centre, radius});
  }

  // True when a sphere of `radius` at `centre` keeps `gap` from every bead added.
  bool clear(const drumix::Vec3& centre, double radius, double gap) const {
    const auto c = cell_of(centre);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cells_.find(key({c[0] + dx, c[1] + dy, c[2] + dz}));
          if (it == cells_.end()) continue;
          for (const auto& [x, r] : it->second) {
            const double reach = r + radius + gap;
            if ((x - centre).squaredNorm() < reach * reach) return false;
          }
        }
    return true;
  }

 private:
  std::array<std::int64_t, 3> cell_of(const drumix::Vec3& x) const {
    return {static_cast<std::int64_t>(std::floor(x.x() / cell_)),
            static_cast<std::int64_t>(std::floor(x.y() / cell_)),
            static_cast<std::int64_t>(std::floor(x.z() / cell_))};
  }
  static std::int64_t key(const std::array<std::int64_t, 3>& c) {
    // Drums are far smaller than 2^20 cells across.
    return ((c[0] + (1 << 20)) << 42) | ((c[1] + (1 << 20)) << 21) | (c[2] + (1 << 20));
  }

  double cell_;
  std::unordered_map<std::int64_t, std::vector<std::pair<drumix::Vec3, double>>> cells_;
};

}  // namespace job
