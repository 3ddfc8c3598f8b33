#include "mixing/nearest_neighbour.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>

#include "core/error.h"

namespace mixing {

namespace {

// nanoflann's dataset interface over single-precision copies of the centres. Single precision
// resolves 1e-7 of the bed's size (0.03 um in a 0.3 m drum), far below any bead, and makes the
// million-particle search 20 % faster than double; only an exact tie between the k-th and
// (k+1)-th neighbour at that resolution could be decided differently.
struct PositionsAdaptor {
  const std::vector<std::array<float, 3>>& positions;

  std::size_t kdtree_get_point_count() const { return positions.size(); }
  float kdtree_get_pt(std::size_t index, std::size_t dim) const { return positions[index][dim]; }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox&) const {
    return false;
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PositionsAdaptor>,
                                        PositionsAdaptor, 3, std::uint32_t>;

// Leaf size measured on 10^6 random particles with k = 12: 20 was fastest among 6 to 32.
constexpr std::size_t kLeafSize = 20;

}  // namespace

int neighbour_count(const ParticleBed& bed, const NearestNeighbourOptions& options) {
  if (options.k < 1) throw drumix::Error("nearest-neighbour index", "k must be at least 1");
  long k = options.k;
  if (options.rule == NeighbourRule::kScaleWithCountRatio) {
    const SpeciesCounts counts = count_species(bed, select_all(bed));
    const std::size_t minor = std::min(counts.species0, counts.species1);
    const std::size_t major = std::max(counts.species0, counts.species1);
    if (minor == 0) {
      throw drumix::Error("nearest-neighbour index",
                          "the bed holds one species only; the index needs two");
    }
    k = std::lround(static_cast<double>(options.k) * static_cast<double>(major) /
                    static_cast<double>(minor));
  }
  if (static_cast<std::size_t>(k) + 1 > bed.size()) {
    throw drumix::Error("nearest-neighbour index",
                        "k = " + std::to_string(k) + " neighbours need at least " +
                            std::to_string(k + 1) + " particles, the bed has " +
                            std::to_string(bed.size()));
  }
  return static_cast<int>(k);
}

namespace {

// Spreads the low 21 bits of v so that two zero bits separate each (for 3D Morton codes).
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

// The bed's particles in Morton (Z-curve) order of their centres: a k-d tree over this copy has
// leaves whose points are also neighbours in memory (10 % faster on 10^6 random particles
// than the bed's own order, and independent of it).
std::vector<std::uint32_t> morton_order(const std::vector<drumix::Vec3>& positions) {
  drumix::Vec3 lower = drumix::Vec3::Constant(std::numeric_limits<double>::infinity());
  drumix::Vec3 upper = -lower;
  for (const auto& p : positions) {
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  const double extent = std::max((upper - lower).maxCoeff(), 1e-300);
  const double scale = static_cast<double>((1u << 21) - 1) / extent;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(positions.size());
  for (std::uint32_t i = 0; i < positions.size(); ++i) {
    const drumix::Vec3 q = (positions[i] - lower) * scale;
    keyed[i] = {spread_bits(static_cast<std::uint64_t>(q.x())) |
                    spread_bits(static_cast<std::uint64_t>(q.y())) << 1 |
                    spread_bits(static_cast<std::uint64_t>(q.z())) << 2,
                i};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::uint32_t> order(positions.size());
  for (std::size_t r = 0; r < keyed.size(); ++r) order[r] = keyed[r].second;
  return order;
}

}  // namespace

std::vector<int> different_species_neighbours(const ParticleBed& bed, const Selection& selection,
                                              int k) {
  // Sorted copies of centres and species; `rank_of[i]` is particle i's place in them.
  const std::vector<std::uint32_t> order = morton_order(bed.positions);
  std::vector<std::array<float, 3>> positions(bed.size());
  std::vector<std::uint8_t> species(bed.size());
  std::vector<std::uint32_t> rank_of(bed.size());
  for (std::uint32_t r = 0; r < order.size(); ++r) {
    const auto& p = bed.positions[order[r]];
    positions[r] = {static_cast<float>(p.x()), static_cast<float>(p.y()),
                    static_cast<float>(p.z())};
    species[r] = bed.species[order[r]];
    rank_of[order[r]] = r;
  }

  PositionsAdaptor adaptor{positions};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
  tree.buildIndex();

  // Queries in Morton order too, so that consecutive ones walk the same part of the tree.
  std::vector<std::int64_t> slot_of_rank(bed.size(), -1);
  for (std::size_t j = 0; j < selection.size(); ++j) slot_of_rank[rank_of[selection[j]]] = j;

  const std::size_t wanted = static_cast<std::size_t>(k) + 1;  // the particle finds itself too
  std::vector<std::uint32_t> found(wanted);
  std::vector<float> distance_sq(wanted);
  std::vector<int> n_diff(selection.size());
  for (std::uint32_t self = 0; self < bed.size(); ++self) {
    const std::int64_t j = slot_of_rank[self];
    if (j < 0) continue;
    const std::size_t n =
        tree.knnSearch(positions[self].data(), wanted, found.data(), distance_sq.data());
    // Drop the particle itself; if another particle sits exactly on it, the tie may have pushed
    // it out of the list, and then the farthest candidate goes instead.
    int different = 0;
    int counted = 0;
    for (std::size_t m = 0; m < n && counted < k; ++m) {
      if (found[m] == self) continue;
      ++counted;
      if (species[found[m]] != species[self]) ++different;
    }
    n_diff[j] = different;
  }
  return n_diff;
}

NearestNeighbourResult nearest_neighbour_index_from_counts(const ParticleBed& bed,
                                                           const Selection& selection,
                                                           const std::vector<int>& n_diff,
                                                           int k_used) {
  if (selection.empty()) {
    throw drumix::Error("nearest-neighbour index", "the region holds no particle");
  }
  const SpeciesCounts bed_counts = count_species(bed, select_all(bed));
  if (bed_counts.species0 == 0 || bed_counts.species1 == 0) {
    throw drumix::Error("nearest-neighbour index",
                        "the bed holds one species only; the index needs two");
  }
  // Integer sums: the result is exactly the same in whatever order the particles come.
  std::uint64_t sum_different = 0;
  std::uint64_t sum_others = 0;
  for (std::size_t j = 0; j < selection.size(); ++j) {
    sum_different += static_cast<std::uint64_t>(n_diff[j]);
    sum_others += bed.species[selection[j]] == 0 ? bed_counts.species1 : bed_counts.species0;
  }
  const double n_selected = static_cast<double>(selection.size());
  const double index = 2.0 * static_cast<double>(sum_different) / (k_used * n_selected);
  const double random = 2.0 * static_cast<double>(sum_others) /
                        ((static_cast<double>(bed.size()) - 1.0) * n_selected);
  NearestNeighbourResult result;
  result.particles = selection.size();
  result.k_used = k_used;
  result.index = index;
  result.normalised = index / random;
  return result;
}

NearestNeighbourResult nearest_neighbour_index(const ParticleBed& bed, const Selection& selection,
                                               const NearestNeighbourOptions& options) {
  const int k = neighbour_count(bed, options);
  const auto n_diff = different_species_neighbours(bed, selection, k);
  return nearest_neighbour_index_from_counts(bed, selection, n_diff, k);
}

}  // namespace mixing
