#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/vec3.h"
#include "mixing/particle_bed.h"
#include "mixing/region.h"

namespace mixing {

// nx x ny x nz equal cells over a box; by default the bounding box of the measured centres.
struct CartesianGrid {
  std::array<int, 3> cells{10, 10, 10};
  std::optional<Box> bounds;
};

// How the radial cell boundaries of a cylindrical grid are placed.
enum class RadialSpacing {
  kEqualWidth,  // r_k = k R / nr
  kEqualArea,   // r_k = R sqrt(k / nr): every ring has the same cross-section
};

// nr x ntheta x nz cells about an axis: rings from the axis to `r_max` (default: the largest radial
// distance of a measured centre), equal sectors of angle, equal slabs along the axis over the
// centres' axial extent. theta = 0 lies along a fixed direction perpendicular to the axis (the
// coordinate axis least aligned with it, made perpendicular), so cells are reproducible.
struct CylindricalGrid {
  std::array<int, 3> cells{4, 8, 5};  // nr, ntheta, nz
  Axis axis;
  std::optional<double> r_max;
  RadialSpacing spacing = RadialSpacing::kEqualWidth;
};

using Grid = std::variant<CartesianGrid, CylindricalGrid>;

// Short human name of a grid, e.g. "cartesian 10x10x10" or "cylindrical 4x8x5".
std::string grid_name(const Grid& grid);

// What a cell's concentration counts.
enum class ConcentrationBasis {
  kCount,   // share of species-1 particles in the cell
  kVolume,  // share of species-1 solid volume (sum of r^3): the right measure for bi-disperse beds
};

struct LaceyOptions {
  // Cells holding fewer particles are left out (their statistics are noise) and counted.
  int min_particles_per_cell = 10;
  ConcentrationBasis basis = ConcentrationBasis::kVolume;
};

// Lacey index M = (S0^2 - S^2) / (S0^2 - SR^2) over the cells that hold at least the minimum:
//   c_i  concentration of species 1 in cell i (count or volume share),
//   p    the same share over all particles in the used cells,
//   S^2  = (1/N_cells) sum_i (c_i - p)^2, the plain (unweighted) variance over used cells,
//   S0^2 = p (1 - p), fully segregated,
//   SR^2 = p (1 - p) / n, fully random, n the mean number of particles per used cell.
// M is 0 for a segregated bed and about 1 for a random one; it depends on the grid, which is why
// several grids are measured together.
struct LaceyResult {
  std::string grid;
  double index = 0.0;
  double p = 0.0;
  double variance = 0.0;             // S^2
  double segregated_variance = 0.0;  // S0^2
  double random_variance = 0.0;      // SR^2
  double mean_particles_per_cell = 0.0;
  std::size_t cells_total = 0;
  std::size_t cells_used = 0;
  std::size_t cells_excluded = 0;  // cells holding at least one particle but fewer than the minimum
  std::size_t cells_empty = 0;
  std::size_t particles_excluded = 0;  // particles in excluded cells
  std::size_t particles_outside = 0;   // particles outside explicit bounds or beyond r_max
};

// Throws drumix::Error when the grid has no usable cell, the used cells hold one species only, or
// the grid parameters are invalid.
LaceyResult lacey_index(const ParticleBed& bed, const Selection& selection, const Grid& grid,
                        const LaceyOptions& options = {});

// One call, several grids: the grid dependence of the index.
std::vector<LaceyResult> lacey_indices(const ParticleBed& bed, const Selection& selection,
                                       const std::vector<Grid>& grids,
                                       const LaceyOptions& options = {});

}  // namespace mixing
