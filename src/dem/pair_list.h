#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/cell_grid.h"
#include "dem/sphere.h"

namespace dem {

// The neighbour list: a half list in CSR form. Row i holds the partners j > i of particle i,
// partner[row_start[i]] .. partner[row_start[i + 1] - 1], sorted; a pair is listed when its
// centres are at most R_i + R_j + skin apart. The engine stores each pair's contact history
// beside it, at the same index.
struct PairList {
  std::vector<std::uint32_t> row_start;  // one entry per particle, and one more
  std::vector<std::uint32_t> partner;

  std::size_t size() const { return partner.size(); }
  // Particles the list was built for (0 before the first build).
  std::size_t rows() const { return row_start.empty() ? 0 : row_start.size() - 1; }
};

// Builds pair lists through the cell grid. It keeps its working arrays from one build to the
// next, so that a build allocates (and page-faults) nothing new once the bed has settled.
class PairListBuilder {
 public:
  // Every pair of `spheres` within R_i + R_j + skin into `list`, searched on `threads` threads;
  // the list is the same on any thread count. `grid` must cover the spheres.
  void build(const CellGrid& grid, const std::vector<Sphere>& spheres, double skin, int threads,
             PairList& list);

  // Bytes held by the working arrays.
  std::size_t memory_bytes() const;

 private:
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_of_;
  std::vector<std::uint32_t> members_;
  std::vector<std::uint32_t> fill_;
  std::vector<std::vector<std::uint64_t>> found_;  // per thread
};

// The oracle for PairListBuilder: every pair checked, O(N^2) (scene option reference_search).
void build_pair_list_by_brute_force(const std::vector<Sphere>& spheres, double skin,
                                    PairList& list);

}  // namespace dem
