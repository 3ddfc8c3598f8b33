#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/vec3.h"
#include "dem/particle_arrays.h"

namespace dem {

// The complete state of a running engine, as plain data. Copying it out and restoring it into a
// fresh engine built from the same Scene continues bit-identically: the arrays are in the
// engine's internal order, and the neighbour lists are rebuilt from the positions of the last
// build, which reproduces them exactly. store/ serialises this struct; nothing else is needed.
// Its particle arrays (ParticleArrays) are per particle, in the engine's internal order.
struct EngineState : ParticleArrays {
  // Version 2 dropped the engine's random generator (version 1's `random`), which it never drew
  // from.
  static constexpr int kFormatVersion = 2;

  std::uint64_t step = 0;
  double time = 0.0;  // [s]

  // Contact histories (tangential ξ [m], rolling spring torque [N m]) of the pairs and wall
  // contacts with a non-zero history, keyed by particle ids and wall/group.
  struct PairHistory {
    std::uint32_t id_a = 0;  // id_a < id_b
    std::uint32_t id_b = 0;
    std::array<double, 6> values{};
  };
  struct WallHistory {
    std::uint32_t id = 0;
    std::uint32_t wall = 0;
    std::uint32_t group = 0;
    std::array<double, 6> values{};
  };
  std::vector<PairHistory> pair_histories;
  std::vector<WallHistory> wall_histories;

  double time_at_build = 0.0;  // wall poses of the last neighbour build
  std::uint64_t neighbour_builds = 0;
  double work_by_walls = 0.0;   // [J], work of moving walls on the particles
  double initial_energy = 0.0;  // [J], for the dissipation of the energy budget
};

}  // namespace dem
