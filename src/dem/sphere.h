#pragma once

namespace dem {

// Position and radius of a particle in one 32-byte record: the only per-particle data that the
// pair search and the contact detection read, and where the pair forces in lanes take positions
// and radii from, so that each neighbour costs one cache line half instead of a position and a
// radius in two arrays.
struct alignas(32) Sphere {
  double x, y, z, radius;
};

}  // namespace dem
