#pragma once

#include <algorithm>
#include <cstdint>
#include <random>

#include "mixing/particle_bed.h"

namespace mixing::testing {

// `n` centres uniformly at random in the unit cube; species 1 with probability `fraction1`.
inline ParticleBed random_bed(std::size_t n, double fraction1, std::uint64_t seed,
                              double radius = 0.005) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ParticleBed bed;
  bed.positions.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = unit(rng);
    const double y = unit(rng);
    const double z = unit(rng);
    bed.positions.emplace_back(x, y, z);
    bed.species.push_back(unit(rng) < fraction1 ? 1 : 0);
    bed.radii.push_back(radius);
  }
  return bed;
}

// The same bed split by species: species 0 where x < 0.5, species 1 elsewhere.
inline ParticleBed split_bed(ParticleBed bed) {
  for (std::size_t i = 0; i < bed.size(); ++i) bed.species[i] = bed.positions[i].x() < 0.5 ? 0 : 1;
  return bed;
}

// The bed with its particles in another order (a permutation from `seed`).
inline ParticleBed shuffled(const ParticleBed& bed, std::uint64_t seed) {
  std::vector<std::size_t> order(bed.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  ParticleBed out;
  for (auto i : order) {
    out.positions.push_back(bed.positions[i]);
    out.species.push_back(bed.species[i]);
    out.radii.push_back(bed.radii[i]);
  }
  return out;
}

}  // namespace mixing::testing
