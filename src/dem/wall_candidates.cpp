#include "dem/wall_candidates.h"

#include <algorithm>
#include <array>
#include <utility>

#include "core/parallel.h"
#include "geometry/aabb.h"

namespace dem {

namespace {

// Empties `out` for `particles` particles, to be filled by append_candidates in particle order.
void start_candidates(std::size_t particles, WallCandidates& out) {
  out.candidate_start.assign(particles + 1, 0);
  out.candidate_element.clear();
  out.candidate_slot.clear();
  out.slot_start.assign(particles + 1, 0);
  out.slot_group.clear();
}

// Particle i's candidates `found` (in group order), each in its group's slot: one history slot
// per group.
void append_candidates(const std::vector<WallElementRef>& elements, std::uint32_t i,
                       const std::uint32_t* found, std::size_t count, WallCandidates& out) {
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t e = found[k];
    if (out.slot_group.size() == out.slot_start[i] || out.slot_group.back() != elements[e].group) {
      out.slot_group.push_back(elements[e].group);
    }
    out.candidate_element.push_back(e);
    out.candidate_slot.push_back(static_cast<std::uint32_t>(out.slot_group.size() - 1));
  }
  out.candidate_start[i + 1] = static_cast<std::uint32_t>(out.candidate_element.size());
  out.slot_start[i + 1] = static_cast<std::uint32_t>(out.slot_group.size());
}

}  // namespace

void WallCandidateBuilder::build(const CellGrid& grid, const std::vector<Wall>& walls,
                                 const WallElements& wall_elements,
                                 const std::vector<WallPose>& poses, double time,
                                 const std::vector<drumix::Vec3>& positions,
                                 const std::vector<double>& radius, double max_radius,
                                 double margin, WallCandidates& out, int threads) {
  const std::vector<WallElementRef>& elements = wall_elements.elements;
  const std::size_t n = positions.size();
  const std::size_t cells = grid.cell_count();
  const double inflate = max_radius + margin;
  const auto& dims = grid.dims();
  const drumix::Vec3 grid_lower = grid.lower();
  const drumix::Vec3 grid_upper =
      grid_lower + grid.cell_size() * drumix::Vec3(dims[0], dims[1], dims[2]);
  // The working arrays are members, kept from one rebuild to the next: no allocation per build
  // once they have grown.
  auto& ranges = ranges_;
  auto& binned = binned_;
  ranges.resize(elements.size());
  binned.assign(elements.size(), 0);
  std::vector<std::uint32_t>& cell_start = cell_start_;
  cell_start.assign(cells + 1, 0);
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const auto& ref = elements[e];
    if (!poses[ref.wall].active) continue;
    geometry::Aabb box = geometry::transformed(ref.body_bounds, walls[ref.wall].motion, time);
    box.lower -= drumix::Vec3::Constant(inflate);
    box.upper += drumix::Vec3::Constant(inflate);
    if ((box.upper.array() < grid_lower.array()).any() ||
        (box.lower.array() > grid_upper.array()).any()) {
      continue;
    }
    ranges[e] = {grid.coordinates(box.lower.cwiseMax(grid_lower)),
                 grid.coordinates(box.upper.cwiseMin(grid_upper))};
    binned[e] = 1;
    const auto& [lo, hi] = ranges[e];
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x) ++cell_start[grid.index({x, y, z}) + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start[c + 1] += cell_start[c];
  auto& cell_elements = cell_elements_;
  cell_elements.resize(cell_start[cells]);
  {
    auto& fill = fill_;
    fill.assign(cell_start.begin(), cell_start.end() - 1);
    for (std::uint32_t e = 0; e < elements.size(); ++e) {
      if (!binned[e]) continue;
      const auto& [lo, hi] = ranges[e];
      for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y)
          for (int x = lo[0]; x <= hi[0]; ++x) cell_elements[fill[grid.index({x, y, z})]++] = e;
    }
  }

  // Each thread searches a contiguous range of particles into its own list (each particle's
  // candidates in group order, then element order, and their count); the lists are then
  // appended in particle order, so the result is the same on any thread count.
  const int teams = std::max(1, threads);
  found_.resize(static_cast<std::size_t>(teams));
  found_count_.resize(n);
  std::size_t team = 1;  // the team OpenMP actually gave
  // The first particle of thread t in a team of `of` (thread `of` ends the last range).
  const auto first_of = [n](std::size_t t, std::size_t of) { return n * t / of; };
  DRUMIX_OMP(omp parallel num_threads(teams) if (teams > 1)) {
    const auto t = static_cast<std::size_t>(drumix::thread_index());
    const auto size = static_cast<std::size_t>(drumix::team_size());
    if (t == 0) team = size;
    std::vector<std::uint32_t>& found = found_[t];
    found.clear();
    for (std::size_t i = first_of(t, size); i < first_of(t + 1, size); ++i) {
      const std::size_t first = found.size();
      const std::uint32_t c = grid.cell_of(positions[i]);
      for (std::uint32_t m = cell_start[c]; m < cell_start[c + 1]; ++m) {
        const std::uint32_t e = cell_elements[m];
        const auto& ref = elements[e];
        const drumix::Vec3 body =
            poses[ref.wall].to_body(walls[ref.wall].motion.origin, positions[i]);
        // Most elements of the cell are out of reach, which a triangle's distance bound tells
        // at a fraction of the exact test's cost (and never wrongly).
        if (wall_elements.distance_bounds[e].beyond(body, radius[i] + margin)) continue;
        if (geometry::within_reach(ref.element, body, radius[i] + margin)) {
          found.push_back(e);
        }
      }
      std::sort(found.begin() + static_cast<std::ptrdiff_t>(first), found.end(),
                [&](std::uint32_t a, std::uint32_t b) {
                  return std::make_pair(elements[a].group, a) <
                         std::make_pair(elements[b].group, b);
                });
      found_count_[i] = static_cast<std::uint32_t>(found.size() - first);
    }
  }
  start_candidates(n, out);
  for (std::size_t t = 0; t < team; ++t) {
    const std::uint32_t* next = found_[t].data();
    for (std::size_t i = first_of(t, team); i < first_of(t + 1, team); ++i) {
      append_candidates(elements, static_cast<std::uint32_t>(i), next, found_count_[i], out);
      next += found_count_[i];
    }
  }
}

std::size_t WallCandidateBuilder::memory_bytes() const {
  std::size_t words = cell_elements_.capacity() + fill_.capacity() + found_count_.capacity();
  for (const auto& found : found_) words += found.capacity();
  return cell_start_.capacity() * sizeof(cell_start_[0]) + ranges_.capacity() * sizeof(ranges_[0]) +
         binned_.capacity() + words * sizeof(std::uint32_t);
}

void list_every_wall_element(const WallElements& elements, const std::vector<WallPose>& poses,
                             std::size_t particles, WallCandidates& out) {
  std::vector<std::uint32_t> active;
  for (std::uint32_t e = 0; e < elements.elements.size(); ++e) {
    if (poses[elements.elements[e].wall].active) active.push_back(e);
  }
  std::stable_sort(active.begin(), active.end(), [&](std::uint32_t a, std::uint32_t b) {
    return elements.elements[a].group < elements.elements[b].group;
  });
  start_candidates(particles, out);
  for (std::uint32_t i = 0; i < particles; ++i) {
    append_candidates(elements.elements, i, active.data(), active.size(), out);
  }
}

}  // namespace dem
