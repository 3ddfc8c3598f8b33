#include "dem/insertion.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "core/error.h"

namespace dem {

std::vector<ParticleInit> lattice_fill_up_to(std::size_t count, double radius, std::uint8_t species,
                                             const drumix::Vec3& lower, const drumix::Vec3& upper,
                                             const PlacementRegion& inside, drumix::Random& random,
                                             double spacing_factor, double jitter,
                                             const drumix::Vec3& velocity) {
  if (!(radius > 0.0) || !(spacing_factor >= 1.0)) {
    throw drumix::Error("insertion", "needs a positive radius and a spacing factor of at least 1");
  }
  const double pitch = spacing_factor * 2.0 * radius;  // nearest-neighbour distance
  // Per coordinate, so that the jitter vector (up to sqrt(3) times longer) moves two neighbours
  // together by at most jitter x their gap: no two beads ever overlap.
  const double play = 0.5 * jitter * (pitch - 2.0 * radius) / std::sqrt(3.0);
  const double cell = pitch * std::sqrt(2.0);  // fcc cube edge
  const drumix::Vec3 basis[4] = {drumix::Vec3(0, 0, 0), drumix::Vec3(0.5, 0.5, 0),
                                 drumix::Vec3(0.5, 0, 0.5), drumix::Vec3(0, 0.5, 0.5)};
  // Counted in double first: a box given in millimetres instead of metres would otherwise ask for
  // ~1e14 sites (or overflow int) before the count is compared.
  std::array<int, 3> n{};
  double sites_in_box = 4.0;
  for (int d = 0; d < 3; ++d) {
    // One cell more than fits whole: the sites of the last, partial cell that lie in the box
    // and the region are used too (a narrow drum would otherwise lose a sixth of its layers).
    const double cells = std::max(0.0, std::floor((upper[d] - lower[d]) / cell) + 1.0);
    sites_in_box *= cells;
    n[d] = cells < 1e6 ? static_cast<int>(cells) : 1000000;
  }
  if (sites_in_box > 5e7) {
    throw drumix::Error("insertion", "the box holds " + std::to_string(sites_in_box) +
                                         " lattice sites for " + std::to_string(count) +
                                         " beads: is it in metres?");
  }
  std::vector<std::tuple<double, double, double>> sites;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        for (const auto& b : basis) {
          const drumix::Vec3 site =
              lower + cell * (drumix::Vec3(i, j, k) + b) + drumix::Vec3::Constant(0.5 * pitch);
          if ((site.array() <= upper.array()).all() && inside(site)) {
            sites.emplace_back(site.z(), site.y(), site.x());
          }
        }
  std::sort(sites.begin(), sites.end());  // bottom up
  std::vector<ParticleInit> beads;
  beads.reserve(std::min(count, sites.size()));
  for (std::size_t s = 0; s < sites.size() && beads.size() < count; ++s) {
    const auto& [z, y, x] = sites[s];
    ParticleInit bead;
    const drumix::Vec3 site(x, y, z);
    bead.position = site + play * drumix::Vec3(random.uniform(-1, 1), random.uniform(-1, 1),
                                               random.uniform(-1, 1));
    // The region was checked at the site; a jitter that takes the bead out of it (closer to a
    // wall than the region allows) is not applied.
    if (!inside(bead.position)) bead.position = site;
    bead.velocity = velocity;
    bead.radius = radius;
    bead.species = species;
    beads.push_back(bead);
  }
  return beads;
}

std::vector<ParticleInit> lattice_fill(std::size_t count, double radius, std::uint8_t species,
                                       const drumix::Vec3& lower, const drumix::Vec3& upper,
                                       const PlacementRegion& inside, drumix::Random& random,
                                       double spacing_factor, double jitter,
                                       const drumix::Vec3& velocity) {
  auto beads = lattice_fill_up_to(count, radius, species, lower, upper, inside, random,
                                  spacing_factor, jitter, velocity);
  if (beads.size() < count) {
    throw drumix::Error("insertion", "the region holds only " + std::to_string(beads.size()) +
                                         " lattice sites for " + std::to_string(count) +
                                         " beads of radius " + std::to_string(radius) + " m");
  }
  return beads;
}

}  // namespace dem
