#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/vec3.h"

namespace mixing {

// A particle bed as the mixing indices see it: centres [m], species (0 or 1) and radii [m], one
// entry per particle in the same order. Indices never depend on that order.
struct ParticleBed {
  std::vector<drumix::Vec3> positions;
  std::vector<std::uint8_t> species;
  std::vector<double> radii;

  std::size_t size() const { return positions.size(); }
};

// Indices into a ParticleBed: the particles a measurement covers (a region, or all of them).
using Selection = std::vector<std::uint32_t>;

// Every particle of the bed, in order.
Selection select_all(const ParticleBed& bed);

// Particle counts of species 0 and 1 among `selection`.
struct SpeciesCounts {
  std::size_t species0 = 0;
  std::size_t species1 = 0;
  std::size_t total() const { return species0 + species1; }
};
SpeciesCounts count_species(const ParticleBed& bed, const Selection& selection);

}  // namespace mixing
