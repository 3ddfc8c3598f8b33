#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "core/random.h"
#include "core/vec3.h"
#include "dem/scene.h"

namespace dem {

// Where beads may be placed: their centres must satisfy `inside`, which the caller builds from
// the vessel (e.g. within the drum radius minus a bead radius, on one side of the splitter).
using PlacementRegion = std::function<bool(const drumix::Vec3& centre)>;

// `count` beads of `radius` and `species` on a face-centred cubic lattice whose nearest sites are
// spacing_factor * 2 radius apart (packing 0.74 / spacing_factor^3, so a half drum takes the
// study's bed), filling the region from the bottom (lowest z first, then y, then x),
// each centre jittered by up to `jitter` * (pitch − 2 radius) / 2 in any direction (each coordinate
// by up to that / sqrt(3)) so that
// no two overlap and the lattice's symmetry does not survive the first collisions. Lattice
// points come from the box [lower, upper]. Fails fast with drumix::Error when the region holds
// fewer lattice points than requested, instead of a trial-and-error insertion that slows down
// as the vessel fills.
std::vector<ParticleInit> lattice_fill(std::size_t count, double radius, std::uint8_t species,
                                       const drumix::Vec3& lower, const drumix::Vec3& upper,
                                       const PlacementRegion& inside, drumix::Random& random,
                                       double spacing_factor = 1.05, double jitter = 0.9,
                                       const drumix::Vec3& velocity = drumix::Vec3::Zero());

// As lattice_fill, but a region too small for `count` beads gets as many as it holds (possibly
// none): one wave of an insertion that lets each wave fall before the next.
std::vector<ParticleInit> lattice_fill_up_to(std::size_t count, double radius, std::uint8_t species,
                                             const drumix::Vec3& lower, const drumix::Vec3& upper,
                                             const PlacementRegion& inside, drumix::Random& random,
                                             double spacing_factor = 1.05, double jitter = 0.9,
                                             const drumix::Vec3& velocity = drumix::Vec3::Zero());

}  // namespace dem
