#pragma once

#include <cstdint>
#include <vector>

#include "core/vec3.h"

namespace dem {

// Particle arrays (structure of arrays), all in the engine's internal order, which changes when
// the particles are sorted along the neighbour grid. `id` is the stable name of a particle.
struct Particles {
  std::vector<std::uint32_t> id;
  std::vector<std::uint8_t> species;
  std::vector<std::uint16_t> particle_class;    // index into the engine's class tables
  std::vector<double> radius;                   // [m]
  std::vector<double> mass;                     // [kg]
  std::vector<double> inverse_mass;             // [1/kg]
  std::vector<double> inverse_inertia;          // 1 / (0.4 m R^2) [1/(kg m2)]
  std::vector<drumix::Vec3> position;           // [m]
  std::vector<drumix::Vec3> velocity;           // [m/s]
  std::vector<drumix::Vec3> angular_velocity;   // [rad/s]
  std::vector<drumix::Vec3> force;              // [N]
  std::vector<drumix::Vec3> torque;             // [N m]
  std::vector<drumix::Vec3> position_at_build;  // [m], at the last neighbour build

  std::size_t size() const { return id.size(); }

  // Reorders every array: new slot k takes old slot order[k].
  void permute(const std::vector<std::uint32_t>& order);
};

}  // namespace dem
