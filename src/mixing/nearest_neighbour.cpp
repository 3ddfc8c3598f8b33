#include "mixing/nearest_neighbour.h"

#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>

#include "core/error.h"

namespace mixing {

namespace {

// nanoflann's dataset interface over the bed's positions, without copying them.
struct PositionsAdaptor {
  const std::vector<drumix::Vec3>& positions;

  std::size_t kdtree_get_point_count() const { return positions.size(); }
  double kdtree_get_pt(std::size_t index, std::size_t dim) const { return positions[index][dim]; }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox&) const {
    return false;
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PositionsAdaptor>,
                                        PositionsAdaptor, 3, std::uint32_t>;

// Small leaves: queries dominate the cost (k = 12 in a dense 3D bed), not the build.
constexpr std::size_t kLeafSize = 12;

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

std::vector<int> different_species_neighbours(const ParticleBed& bed, const Selection& selection,
                                              int k) {
  PositionsAdaptor adaptor{bed.positions};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
  tree.buildIndex();

  // Query in the tree's leaf order so that consecutive queries touch the same nodes and points;
  // this roughly halves the time on a million-particle bed against bed order.
  std::vector<std::uint32_t> leaf_rank(bed.size());
  for (std::uint32_t rank = 0; rank < tree.vAcc.size(); ++rank) leaf_rank[tree.vAcc[rank]] = rank;
  std::vector<std::uint32_t> order(selection.size());
  for (std::uint32_t j = 0; j < order.size(); ++j) order[j] = j;
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return leaf_rank[selection[a]] < leaf_rank[selection[b]];
  });

  const std::size_t wanted = static_cast<std::size_t>(k) + 1;  // the particle finds itself too
  std::vector<std::uint32_t> found(wanted);
  std::vector<double> distance_sq(wanted);
  std::vector<int> n_diff(selection.size());
  for (const std::uint32_t j : order) {
    const std::uint32_t i = selection[j];
    const std::size_t n = tree.knnSearch(bed.positions[i].data(), wanted, found.data(),
                                         distance_sq.data());
    // Drop the particle itself; if another particle sits exactly on it, the tie may have pushed
    // it out of the list, and then the farthest candidate goes instead.
    int different = 0;
    int counted = 0;
    for (std::size_t m = 0; m < n && counted < k; ++m) {
      if (found[m] == i) continue;
      ++counted;
      if (bed.species[found[m]] != bed.species[i]) ++different;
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
  const double n_minus_one = static_cast<double>(bed.size()) - 1.0;
  double sum_index = 0.0;
  double sum_random = 0.0;
  for (std::size_t j = 0; j < selection.size(); ++j) {
    sum_index += 2.0 * n_diff[j] / k_used;
    const std::size_t others =
        bed.species[selection[j]] == 0 ? bed_counts.species1 : bed_counts.species0;
    sum_random += 2.0 * static_cast<double>(others) / n_minus_one;
  }
  NearestNeighbourResult result;
  result.particles = selection.size();
  result.k_used = k_used;
  result.index = sum_index / static_cast<double>(selection.size());
  result.normalised = sum_index / sum_random;
  return result;
}

NearestNeighbourResult nearest_neighbour_index(const ParticleBed& bed, const Selection& selection,
                                               const NearestNeighbourOptions& options) {
  const int k = neighbour_count(bed, options);
  const auto n_diff = different_species_neighbours(bed, selection, k);
  return nearest_neighbour_index_from_counts(bed, selection, n_diff, k);
}

}  // namespace mixing
