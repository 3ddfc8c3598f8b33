#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "core/lanes.h"
#include "core/parallel.h"
#include "dem/block_schedule.h"
#include "dem/integration_lanes.h"
#include "dem/particles.h"
#include "dem/sphere.h"

namespace dem {

// The velocity Verlet passes over the beads: the opening half kick and drift, and the closing
// half kick. With lanes the beads up to a multiple of four go four at a time (the same bits,
// integration_lanes.h), the rest one at a time. The closing kick of the beads in lanes runs in
// the force loop, each block as its forces are done, while its beads are in the cache.
class VerletIntegrator {
 public:
  explicit VerletIntegrator(Particles& p) : p_(p) {}
  VerletIntegrator(const VerletIntegrator&) = delete;
  VerletIntegrator& operator=(const VerletIntegrator&) = delete;

  // Whether the passes may use lanes (the scene allows them, the CPU has AVX2).
  void set_lanes(bool lanes) { lanes_ = lanes; }

  // The beads 0 .. beads_in_lanes() - 1, four at a time.
  std::size_t beads_in_lanes() const { return lanes_ ? p_.size() - p_.size() % 4 : 0; }

  // The opening half kick and the drift of every bead, its position copied into `spheres` and
  // its force and torque set to zero for the force loop; returns the largest squared
  // displacement since the last build [m2], not finite where some position is not. On several
  // threads each takes the block of beads it had in the last step's forces, whose arrays its
  // core's caches still hold; before the first, equal shares.
  double kick_drift(std::vector<Sphere>& spheres, const BlockSchedule& schedule, int threads,
                    double dt) {
    const double half = 0.5 * dt;
    const std::size_t n = p_.size();
    double max_sq = 0.0;
    double sum_sq = 0.0;  // std::max drops a NaN; a sum keeps it
    // (max is exact in any order; of the sum only whether it is finite is used)
    const std::size_t in_lanes = beads_in_lanes();
#if DRUMIX_HAVE_LANES
    if (in_lanes > 0) {
      const IntegrationArrays arrays = integration_arrays(spheres);
      DRUMIX_OMP(omp parallel num_threads(threads) if (threads > 1)
                     reduction(max : max_sq) reduction(+ : sum_sq)) {
        const auto t = static_cast<std::size_t>(drumix::thread_index());
        const auto team = static_cast<std::size_t>(drumix::team_size());
        const bool split = schedule.split_for(static_cast<int>(team));
        const std::size_t first = split ? schedule.block_start(t) : in_lanes / 4 * t / team * 4;
        const std::size_t end =
            split ? schedule.block_start(t + 1) : in_lanes / 4 * (t + 1) / team * 4;
        if (first < std::min(end, in_lanes)) {
          const Displacement d = kick_drift_lanes(arrays, first, std::min(end, in_lanes), half, dt);
          max_sq = std::max(max_sq, d.max_sq);
          sum_sq += d.sum_sq;
        }
      }
    }
#else
    (void)schedule;
    (void)threads;
#endif
    for (std::size_t i = in_lanes; i < n; ++i) {
      p_.velocity[i] += half * p_.inverse_mass[i] * p_.force[i];
      p_.position[i] += dt * p_.velocity[i];
      p_.angular_velocity[i] += half * p_.inverse_inertia[i] * p_.torque[i];
      p_.force[i] = drumix::Vec3::Zero();
      p_.torque[i] = drumix::Vec3::Zero();
      const drumix::Vec3& x = p_.position[i];
      spheres[i].x = x.x();
      spheres[i].y = x.y();
      spheres[i].z = x.z();
      const double moved_sq = (x - p_.position_at_build[i]).squaredNorm();
      max_sq = std::max(max_sq, moved_sq);
      sum_sq += moved_sq;
    }
    if (!std::isfinite(sum_sq)) max_sq = sum_sq;
    return max_sq;
  }

  // The closing half kick of beads first .. end - 1 among the beads in lanes (a multiple of four
  // apart).
  void kick_in_lanes([[maybe_unused]] std::vector<Sphere>& spheres,
                     [[maybe_unused]] std::size_t first, [[maybe_unused]] std::size_t end,
                     [[maybe_unused]] double dt) {
#if DRUMIX_HAVE_LANES
    if (first < end) kick_lanes(integration_arrays(spheres), first, end, 0.5 * dt);
#endif
  }

  // The closing half kick of the beads past those in lanes.
  void kick_rest(double dt) {
    const double half = 0.5 * dt;
    for (std::size_t i = beads_in_lanes(); i < p_.size(); ++i) {
      p_.velocity[i] += half * p_.inverse_mass[i] * p_.force[i];
      p_.angular_velocity[i] += half * p_.inverse_inertia[i] * p_.torque[i];
    }
  }

 private:
#if DRUMIX_HAVE_LANES
  IntegrationArrays integration_arrays(std::vector<Sphere>& spheres) {
    static_assert(sizeof(drumix::Vec3) == 3 * sizeof(double), "Vec3 arrays read as 3n doubles");
    return {p_.inverse_mass.data(),
            p_.inverse_inertia.data(),
            p_.radius.data(),
            p_.force.data()->data(),
            p_.torque.data()->data(),
            p_.position_at_build.data()->data(),
            p_.velocity.data()->data(),
            p_.position.data()->data(),
            p_.angular_velocity.data()->data(),
            spheres.data()};
  }
#endif

  Particles& p_;
  bool lanes_ = false;
};

}  // namespace dem
