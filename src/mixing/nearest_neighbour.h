#pragma once

#include <cstddef>
#include <vector>

#include "mixing/particle_bed.h"

namespace mixing {

// How many neighbours each particle looks at.
enum class NeighbourRule {
  // Always `k` neighbours.
  kFixed,
  // The reference study's rule for bi-disperse beds: k is multiplied by the count ratio of the
  // two species over the whole bed, k_used = round(k * N_major / N_minor). Their example: counts n
  // and 2n with k = 12 give 24 neighbours. A 1:1-volume bed of 10 mm and 5 mm beads has a count
  // ratio of 8, so k = 12 becomes 96.
  kScaleWithCountRatio,
};

struct NearestNeighbourOptions {
  int k = 12;
  NeighbourRule rule = NeighbourRule::kFixed;
};

// The nearest-neighbour (contact-based) mixing index of the particles in a selection.
//
// For every selected particle i take its k_used nearest neighbours by centre distance, searched
// among all particles of the bed (a region chooses whose surroundings are measured, not which
// particles may be neighbours), and count n_diff,i, those of the other species.
//   index      = (1/N_sel) * sum_i 2 n_diff,i / k_used          (the reference study's M)
//   normalised = index / E_random
// where E_random is the expected value of `index` when species are assigned at random with the
// bed's composition: a particle of species s has on average N_other(s) / (N - 1) neighbours of the
// other species per neighbour, so E_random = (1/N_sel) sum_i 2 N_other(s_i) / (N - 1). For a whole
// bed this is 4 N0 N1 / (N (N - 1)), i.e. 4x(1-x): the raw index reaches 1 for a random mixture
// only at 50/50 composition, the normalised one at every composition. Both are ~0 when fully
// segregated.
struct NearestNeighbourResult {
  double index = 0.0;
  double normalised = 0.0;
  int k_used = 0;
  std::size_t particles = 0;  // N_sel
};

// k_used for this bed under `options`. Throws drumix::Error when the bed has fewer than k_used + 1
// particles or k < 1.
int neighbour_count(const ParticleBed& bed, const NearestNeighbourOptions& options);

// n_diff,i for every particle of `selection` (same order), from a k-d tree (nanoflann).
std::vector<int> different_species_neighbours(const ParticleBed& bed, const Selection& selection,
                                              int k);

// The index from per-particle counts, as defined above. Throws drumix::Error when the bed holds
// one species only or the selection is empty.
NearestNeighbourResult nearest_neighbour_index_from_counts(const ParticleBed& bed,
                                                           const Selection& selection,
                                                           const std::vector<int>& n_diff,
                                                           int k_used);

NearestNeighbourResult nearest_neighbour_index(const ParticleBed& bed, const Selection& selection,
                                               const NearestNeighbourOptions& options = {});

}  // namespace mixing
