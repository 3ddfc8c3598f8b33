#pragma once

#include <cstdint>
#include <vector>

#include "core/vec3.h"

namespace dem {

// The per-particle state of a running engine, structure of arrays in the engine's internal order
// (which changes when the particles are sorted along the neighbour grid); `id` is the stable name
// of a particle. One definition for the engine's particles (dem::Particles adds the constants
// derived from these) and for its saved state (dem::EngineState, what a checkpoint holds), so the
// two cannot disagree on what a particle is.
struct ParticleArrays {
  std::vector<std::uint32_t> id;
  std::vector<std::uint8_t> species;
  std::vector<double> radius;                   // [m]
  std::vector<drumix::Vec3> position;           // [m]
  std::vector<drumix::Vec3> velocity;           // [m/s]
  std::vector<drumix::Vec3> angular_velocity;   // [rad/s]
  std::vector<drumix::Vec3> force;              // [N], of the last force evaluation
  std::vector<drumix::Vec3> torque;             // [N m], likewise
  std::vector<drumix::Vec3> position_at_build;  // [m], at the last neighbour build

  std::size_t size() const { return id.size(); }
  // Whether every array holds size() entries.
  bool consistent() const {
    const std::size_t n = size();
    return species.size() == n && radius.size() == n && position.size() == n &&
           velocity.size() == n && angular_velocity.size() == n && force.size() == n &&
           torque.size() == n && position_at_build.size() == n;
  }
};

}  // namespace dem
