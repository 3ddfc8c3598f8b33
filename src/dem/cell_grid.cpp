#include "dem/cell_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dem {

CellGrid::CellGrid(const std::vector<drumix::Vec3>& points, double min_cell_size,
                   std::size_t max_cells) {
  drumix::Vec3 lower = drumix::Vec3::Constant(std::numeric_limits<double>::infinity());
  drumix::Vec3 upper = -lower;
  for (const auto& p : points) {
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  if (points.empty()) lower = upper = drumix::Vec3::Zero();
  const drumix::Vec3 extent = (upper - lower).cwiseMax(drumix::Vec3::Constant(min_cell_size));
  double size = min_cell_size;
  while (true) {
    std::size_t cells = 1;
    for (int d = 0; d < 3; ++d) cells *= static_cast<std::size_t>(std::ceil(extent[d] / size));
    if (cells <= std::max<std::size_t>(max_cells, 1)) break;
    size *= 1.25;
  }
  lower_ = lower;
  cell_size_ = size;
  inverse_cell_size_ = 1.0 / size;
  for (int d = 0; d < 3; ++d) {
    dims_[d] = std::max(1, static_cast<int>(std::ceil(extent[d] / size)));
  }
}

}  // namespace dem
