#include "mixing/lacey.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.h"

namespace mixing {

using drumix::Vec3;

namespace {

// Index of the cell along one dimension; points on the upper face go into the last cell.
int bin(double value, double lower, double width, int cells) {
  if (!(width > 0.0)) return 0;
  const int b = static_cast<int>(std::floor((value - lower) / width));
  return std::clamp(b, 0, cells - 1);
}

// More cells than this are no mixing measurement (and would overflow the int cell index).
constexpr double kMaxCells = 1e8;

void check_cells(const std::array<int, 3>& cells, const std::string& name) {
  for (int n : cells) {
    if (n < 1) throw drumix::Error("lacey " + name, "every grid dimension needs at least one cell");
  }
  if (static_cast<double>(cells[0]) * cells[1] * cells[2] > kMaxCells) {
    throw drumix::Error("lacey " + name, "more than 1e8 cells");
  }
}

// A unit vector perpendicular to `u`, chosen deterministically.
Vec3 perpendicular(const Vec3& u) {
  Eigen::Index least = 0;
  u.cwiseAbs().minCoeff(&least);
  Vec3 e = Vec3::Unit(least);
  return (e - e.dot(u) * u).normalized();
}

// Cell index (flattened) of each selected particle; -1 outside the grid (cylinder: beyond r_max).
std::vector<int> assign_cells(const ParticleBed& bed, const Selection& selection,
                              const CartesianGrid& grid) {
  Box box;
  if (grid.bounds) {
    box = *grid.bounds;
  } else {
    box.lower = Vec3::Constant(std::numeric_limits<double>::infinity());
    box.upper = -box.lower;
    for (auto i : selection) {
      box.lower = box.lower.cwiseMin(bed.positions[i]);
      box.upper = box.upper.cwiseMax(bed.positions[i]);
    }
  }
  const auto& n = grid.cells;
  const Vec3 width = (box.upper - box.lower).cwiseQuotient(Vec3(n[0], n[1], n[2]));
  std::vector<int> cell(selection.size());
  for (std::size_t j = 0; j < selection.size(); ++j) {
    const Vec3& p = bed.positions[selection[j]];
    if (grid.bounds &&
        ((p.array() < box.lower.array()).any() || (p.array() > box.upper.array()).any())) {
      cell[j] = -1;
      continue;
    }
    const int ix = bin(p.x(), box.lower.x(), width.x(), n[0]);
    const int iy = bin(p.y(), box.lower.y(), width.y(), n[1]);
    const int iz = bin(p.z(), box.lower.z(), width.z(), n[2]);
    cell[j] = (iz * n[1] + iy) * n[0] + ix;
  }
  return cell;
}

std::vector<int> assign_cells(const ParticleBed& bed, const Selection& selection,
                              const CylindricalGrid& grid) {
  const Vec3 u = grid.axis.direction.normalized();
  const Vec3 e1 = perpendicular(u);
  const Vec3 e2 = u.cross(e1);
  double r_max = 0.0;
  double s_lo = std::numeric_limits<double>::infinity();
  double s_hi = -s_lo;
  for (auto i : selection) {
    const Vec3 d = bed.positions[i] - grid.axis.origin;
    const double s = d.dot(u);
    s_lo = std::min(s_lo, s);
    s_hi = std::max(s_hi, s);
    r_max = std::max(r_max, (d - s * u).norm());
  }
  if (grid.r_max) r_max = *grid.r_max;
  const auto& n = grid.cells;
  const double s_width = (s_hi - s_lo) / n[2];
  const double sector = 2.0 * std::numbers::pi / n[1];
  std::vector<int> cell(selection.size());
  for (std::size_t j = 0; j < selection.size(); ++j) {
    const Vec3 d = bed.positions[selection[j]] - grid.axis.origin;
    const double s = d.dot(u);
    const Vec3 radial = d - s * u;
    const double r = radial.norm();
    if (r > r_max) {
      cell[j] = -1;
      continue;
    }
    const double fraction = r_max > 0.0 ? r / r_max : 0.0;
    const double ring_coordinate =
        grid.spacing == RadialSpacing::kEqualArea ? fraction * fraction : fraction;
    const int ir = std::clamp(static_cast<int>(std::floor(ring_coordinate * n[0])), 0, n[0] - 1);
    double theta = std::atan2(radial.dot(e2), radial.dot(e1));
    if (theta < 0.0) theta += 2.0 * std::numbers::pi;
    const int it = std::clamp(static_cast<int>(std::floor(theta / sector)), 0, n[1] - 1);
    const int is = bin(s, s_lo, s_width, n[2]);
    cell[j] = (is * n[1] + it) * n[0] + ir;
  }
  return cell;
}

}  // namespace

std::string grid_name(const Grid& grid) {
  return std::visit(
      [](const auto& g) {
        using T = std::decay_t<decltype(g)>;
        const std::string prefix = std::is_same_v<T, CartesianGrid> ? "cartesian " : "cylindrical ";
        return prefix + std::to_string(g.cells[0]) + "x" + std::to_string(g.cells[1]) + "x" +
               std::to_string(g.cells[2]);
      },
      grid);
}

LaceyResult lacey_index(const ParticleBed& bed, const Selection& selection, const Grid& grid,
                        const LaceyOptions& options) {
  const std::string name = grid_name(grid);
  const auto& cells_per_dim = std::visit([](const auto& g) { return g.cells; }, grid);
  check_cells(cells_per_dim, name);
  if (options.min_particles_per_cell < 2) {
    throw drumix::Error("lacey " + name,
                        "the minimum number of particles per cell must be at least 2");
  }
  if (selection.empty()) throw drumix::Error("lacey " + name, "the region holds no particle");

  const std::vector<int> cell =
      std::visit([&](const auto& g) { return assign_cells(bed, selection, g); }, grid);
  const std::size_t total_cells =
      static_cast<std::size_t>(cells_per_dim[0]) * cells_per_dim[1] * cells_per_dim[2];

  std::vector<std::size_t> count(total_cells, 0);
  std::vector<double> weight(total_cells, 0.0);
  std::vector<double> weight1(total_cells, 0.0);
  std::size_t outside = 0;
  for (std::size_t j = 0; j < selection.size(); ++j) {
    if (cell[j] < 0) {
      ++outside;
      continue;
    }
    const auto i = selection[j];
    const double r = bed.radii[i];
    const double w = options.basis == ConcentrationBasis::kVolume ? r * r * r : 1.0;
    ++count[cell[j]];
    weight[cell[j]] += w;
    if (bed.species[i] == 1) weight1[cell[j]] += w;
  }

  LaceyResult result;
  result.grid = name;
  result.cells_total = total_cells;
  result.particles_outside = outside;
  double used_weight = 0.0;
  double used_weight1 = 0.0;
  std::size_t used_particles = 0;
  const auto minimum = static_cast<std::size_t>(options.min_particles_per_cell);
  for (std::size_t c = 0; c < total_cells; ++c) {
    if (count[c] == 0) {
      ++result.cells_empty;
    } else if (count[c] < minimum) {
      ++result.cells_excluded;
      result.particles_excluded += count[c];
    } else {
      ++result.cells_used;
      used_particles += count[c];
      used_weight += weight[c];
      used_weight1 += weight1[c];
    }
  }
  if (result.cells_used == 0) {
    throw drumix::Error("lacey " + name, "no cell holds at least " + std::to_string(minimum) +
                                             " particles; use a coarser grid or a lower minimum");
  }
  if (!(used_weight > 0.0)) {
    throw drumix::Error("lacey " + name, "the particles in the used cells have zero volume");
  }
  const double p = used_weight1 / used_weight;
  if (p <= 0.0 || p >= 1.0) {
    throw drumix::Error("lacey " + name,
                        "the used cells hold one species only; the index needs two");
  }
  double sum_sq = 0.0;
  for (std::size_t c = 0; c < total_cells; ++c) {
    if (count[c] < minimum) continue;
    const double deviation = weight1[c] / weight[c] - p;
    sum_sq += deviation * deviation;
  }
  result.p = p;
  result.mean_particles_per_cell =
      static_cast<double>(used_particles) / static_cast<double>(result.cells_used);
  result.variance = sum_sq / static_cast<double>(result.cells_used);
  result.segregated_variance = p * (1.0 - p);
  result.random_variance = result.segregated_variance / result.mean_particles_per_cell;
  result.index = (result.segregated_variance - result.variance) /
                 (result.segregated_variance - result.random_variance);
  return result;
}

std::vector<LaceyResult> lacey_indices(const ParticleBed& bed, const Selection& selection,
                                       const std::vector<Grid>& grids,
                                       const LaceyOptions& options) {
  std::vector<LaceyResult> results;
  results.reserve(grids.size());
  for (const auto& grid : grids) results.push_back(lacey_index(bed, selection, grid, options));
  return results;
}

}  // namespace mixing
