#pragma once

#include <cstddef>

#include "core/lanes.h"
#include "dem/sphere.h"

namespace dem {

// The velocity Verlet passes of Simulation::step four beads at a time, in AVX2 lanes, with the
// scalar loop's IEEE operations in its order (no fused multiply-add), so that every bead gets
// the same bits as one at a time: (½dt·m⁻¹)·F per component added to v, then dt·v to x, and
// likewise for ω; the squared displacement since the build summed (x² + y²) + z², as Eigen does.
// The scalar loop took ~80 instructions a bead for the first pass (the compiler does not
// vectorise 24-byte vectors); here four beads' vectors are three registers.
//
// The arrays are the engine's (Vec3 arrays as 3n doubles); `first` and `last` bound the beads,
// last − first a multiple of 4. Callers check drumix::lanes::cpu_has_lanes() first.
struct Displacement {
  double max_sq = 0.0;  // the largest squared displacement since the build [m²]
  double sum_sq = 0.0;  // their sum: non-finite when some bead's position is (a NaN survives)
};

struct IntegrationArrays {
  const double* inverse_mass;
  const double* inverse_inertia;
  const double* radius;
  double* force;   // read by both passes; the opening pass then clears it for compute_forces
  double* torque;  // likewise
  const double* position_at_build;
  double* velocity;
  double* position;
  double* angular_velocity;
  Sphere* spheres;  // x, y, z set to the new positions, the radius rewritten
};

#if DRUMIX_HAVE_LANES
// The opening half kick and the drift of beads first .. last − 1; their forces and torques are
// then set to zero (the step's force loop adds to them), while their lines are in the cache.
DRUMIX_LANES_ENTRY Displacement kick_drift_lanes(const IntegrationArrays& a, std::size_t first,
                                                 std::size_t last, double half, double dt);
// The closing half kick of beads first .. last − 1.
DRUMIX_LANES_ENTRY void kick_lanes(const IntegrationArrays& a, std::size_t first, std::size_t last,
                                   double half);
#endif

}  // namespace dem
