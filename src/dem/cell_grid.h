#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/vec3.h"

namespace dem {

// A uniform grid of cubic cells over the particles' bounding box, rebuilt at every neighbour
// build. Cells are indexed x fastest; `cell_of` clamps points outside the box to its edge cells.
class CellGrid {
 public:
  CellGrid() = default;

  // Cells of edge at least `min_cell_size` [m] over the bounding box of `points`; the edge grows
  // when the box would need more than `max_cells` cells (a sparse gas in a large box).
  CellGrid(const std::vector<drumix::Vec3>& points, double min_cell_size, std::size_t max_cells);

  std::size_t cell_count() const {
    return static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  }
  double cell_size() const { return cell_size_; }
  const std::array<int, 3>& dims() const { return dims_; }
  const drumix::Vec3& lower() const { return lower_; }

  std::array<int, 3> coordinates(const drumix::Vec3& p) const {
    std::array<int, 3> c{};
    for (int d = 0; d < 3; ++d) {
      const int k = static_cast<int>((p[d] - lower_[d]) * inverse_cell_size_);
      c[d] = k < 0 ? 0 : (k >= dims_[d] ? dims_[d] - 1 : k);
    }
    return c;
  }
  std::uint32_t index(const std::array<int, 3>& c) const {
    return static_cast<std::uint32_t>((c[2] * dims_[1] + c[1]) * dims_[0] + c[0]);
  }
  std::uint32_t cell_of(const drumix::Vec3& p) const { return index(coordinates(p)); }

 private:
  drumix::Vec3 lower_ = drumix::Vec3::Zero();
  double cell_size_ = 1.0;
  double inverse_cell_size_ = 1.0;
  std::array<int, 3> dims_{1, 1, 1};
};

}  // namespace dem
