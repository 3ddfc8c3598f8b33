#include "dem/pair_list.h"

#include <algorithm>

#include "core/parallel.h"
#include "core/vec3.h"

namespace dem {

// Each pair is searched for by its larger bead (the one of higher index when both are equal):
// R_i + R_j + skin <= 2 R_i + skin when R_j <= R_i, so a bead need only scan the box of reach
// 2 R_i + skin. A small bead of a bi-disperse bed (most of the beads) then scans about a third
// of the cells that a reach of R_i + R_max + skin needed, and the list is the same set of pairs
// in the same order, so the stepping does not change. The pairs are binned into their rows
// (by the smaller index) by a counting sort, then each row is sorted by partner.
void PairListBuilder::build(const CellGrid& grid, const std::vector<Sphere>& spheres, double skin,
                            int threads, PairList& list) {
  const auto n = static_cast<std::uint32_t>(spheres.size());
  const std::size_t cells = grid.cell_count();
  const auto centre = [&](std::uint32_t i) {
    return drumix::Vec3(spheres[i].x, spheres[i].y, spheres[i].z);
  };
  cell_start_.assign(cells + 1, 0);
  cell_of_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    cell_of_[i] = grid.cell_of(centre(i));
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  members_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::uint32_t i = 0; i < n; ++i) members_[fill_[cell_of_[i]]++] = i;

  const std::uint32_t* cell_start = cell_start_.data();
  const std::uint32_t* members = members_.data();
  // (row << 32) | partner, per thread; the rows are sorted below, so the order found does not
  // matter.
  found_.resize(static_cast<std::size_t>(threads));
  DRUMIX_OMP(omp parallel num_threads(threads) if (threads > 1)) {
    std::vector<std::uint64_t>& found = found_[static_cast<std::size_t>(drumix::thread_index())];
    found.clear();
    DRUMIX_OMP(omp for schedule(static))
    for (std::uint32_t i = 0; i < n; ++i) {
      const Sphere si = spheres[i];
      // The reach is padded by a relative 1e-9 so that rounding in the box corners cannot drop
      // a pair that the test below (the brute-force search's expression) accepts: that test alone
      // decides.
      const double reach = (2.0 * si.radius + skin) * (1.0 + 1e-9);
      const drumix::Vec3 x = centre(i);
      const auto lo = grid.coordinates(x - drumix::Vec3::Constant(reach));
      const auto hi = grid.coordinates(x + drumix::Vec3::Constant(reach));
      for (int z = lo[2]; z <= hi[2]; ++z) {
        for (int y = lo[1]; y <= hi[1]; ++y) {
          const std::uint32_t first = grid.index({lo[0], y, z});
          const std::uint32_t last = grid.index({hi[0], y, z});
          for (std::uint32_t m = cell_start[first]; m < cell_start[last + 1]; ++m) {
            const std::uint32_t j = members[m];
            const Sphere& sj = spheres[j];
            if (sj.radius > si.radius || (sj.radius == si.radius && j <= i)) continue;
            const drumix::Vec3 d(si.x - sj.x, si.y - sj.y, si.z - sj.z);
            const double cutoff = si.radius + sj.radius + skin;
            if (d.squaredNorm() > cutoff * cutoff) continue;
            const std::uint32_t a = std::min(i, j);
            const std::uint32_t b = std::max(i, j);
            found.push_back((static_cast<std::uint64_t>(a) << 32) | b);
          }
        }
      }
    }
  }
  list.row_start.assign(n + 1, 0);
  std::size_t total = 0;
  for (const auto& found : found_) {
    for (const std::uint64_t f : found) ++list.row_start[(f >> 32) + 1];
    total += found.size();
  }
  for (std::uint32_t i = 0; i < n; ++i) list.row_start[i + 1] += list.row_start[i];
  list.partner.resize(total);
  fill_.assign(list.row_start.begin(), list.row_start.end() - 1);
  for (const auto& found : found_) {
    for (const std::uint64_t f : found) {
      list.partner[fill_[f >> 32]++] = static_cast<std::uint32_t>(f & 0xffffffffu);
    }
  }
  std::vector<std::uint32_t>& partner = list.partner;
  const std::vector<std::uint32_t>& row_start = list.row_start;
  DRUMIX_OMP(omp parallel for num_threads(threads) schedule(static) if (threads > 1))
  for (std::uint32_t i = 0; i < n; ++i) {
    std::sort(partner.begin() + row_start[i], partner.begin() + row_start[i + 1]);
  }
}

std::size_t PairListBuilder::memory_bytes() const {
  const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t total = bytes(cell_start_) + bytes(cell_of_) + bytes(members_) + bytes(fill_);
  for (const auto& f : found_) total += bytes(f);
  return total;
}

void build_pair_list_by_brute_force(const std::vector<Sphere>& spheres, double skin,
                                    PairList& list) {
  const auto n = static_cast<std::uint32_t>(spheres.size());
  list.row_start.assign(n + 1, 0);
  list.partner.clear();
  for (std::uint32_t i = 0; i < n; ++i) {
    const drumix::Vec3 xi(spheres[i].x, spheres[i].y, spheres[i].z);
    for (std::uint32_t j = i + 1; j < n; ++j) {
      const drumix::Vec3 xj(spheres[j].x, spheres[j].y, spheres[j].z);
      const double cutoff = spheres[i].radius + spheres[j].radius + skin;
      if ((xi - xj).squaredNorm() <= cutoff * cutoff) list.partner.push_back(j);
    }
    list.row_start[i + 1] = static_cast<std::uint32_t>(list.partner.size());
  }
}

}  // namespace dem
