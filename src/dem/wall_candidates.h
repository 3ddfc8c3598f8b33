#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/vec3.h"
#include "dem/cell_grid.h"
#include "dem/scene.h"
#include "dem/wall_elements.h"

namespace dem {

// Per particle, the wall elements it may touch before the next neighbour build, and its
// contact-history slots among them: one slot per history group. Both in CSR form:
// particle i's candidates are candidate_start[i] .. candidate_start[i + 1] - 1, sorted by group,
// then by element; its slots are slot_start[i] .. slot_start[i + 1] - 1. The engine stores each
// slot's wall-contact history beside it, at the same index.
struct WallCandidates {
  std::vector<std::uint32_t> candidate_start;    // one entry per particle, and one more
  std::vector<std::uint32_t> candidate_element;  // index into WallElements::elements
  std::vector<std::uint32_t> candidate_slot;     // the candidate's slot
  std::vector<std::uint32_t> slot_start;         // one entry per particle, and one more
  std::vector<std::uint32_t> slot_group;         // index into WallElements::groups
};

// Finds the wall candidates: each element is binned into the cells of the particle grid that
// its world bounds, inflated by the largest radius and the margin, overlap, so each particle
// looks only at its own cell's elements, and keeps those within R_i + margin of its centre.
// The margin is how far a bead and a wall may close in on each other before the next build.
class WallCandidateBuilder {
 public:
  // Candidates of the particles at `positions` (radii `radius`) among the active elements of
  // `walls` as they stand at `time` (`poses`), into `out`, searched on `threads` threads (the
  // same result on any count).
  void build(const CellGrid& grid, const std::vector<Wall>& walls, const WallElements& elements,
             const std::vector<WallPose>& poses, double time,
             const std::vector<drumix::Vec3>& positions, const std::vector<double>& radius,
             double max_radius, double margin, WallCandidates& out, int threads = 1);

  // Bytes held by the working arrays.
  std::size_t memory_bytes() const;

 private:
  // Working arrays, reused from one build to the next.
  std::vector<std::uint32_t> cell_start_;  // per cell, its first entry in cell_elements_
  std::vector<std::pair<std::array<int, 3>, std::array<int, 3>>> ranges_;  // per element, its cells
  std::vector<std::uint8_t> binned_;               // per element: inside the grid and active
  std::vector<std::uint32_t> cell_elements_;       // the elements of each cell
  std::vector<std::uint32_t> fill_;                // per cell, the next free entry while binning
  std::vector<std::vector<std::uint32_t>> found_;  // per thread, its particles' candidates
  std::vector<std::uint32_t> found_count_;         // per particle, how many it has
};

// The oracle for WallCandidateBuilder (scene option reference_search): every active element is a
// candidate of each of the `particles`, in group order, so that the contact loops query them all.
void list_every_wall_element(const WallElements& elements, const std::vector<WallPose>& poses,
                             std::size_t particles, WallCandidates& out);

}  // namespace dem
