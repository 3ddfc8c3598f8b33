#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/vec3.h"
#include "dem/particle_arrays.h"

namespace dem {

// The engine's particles: their state (ParticleArrays, what a checkpoint saves) and the
// constants the engine derives from it at setup, all in the engine's internal order.
struct Particles : ParticleArrays {
  std::vector<std::uint16_t> particle_class;  // index into the engine's class tables
  std::vector<double> mass;                   // [kg]
  std::vector<double> inverse_mass;           // [1/kg]
  std::vector<double> inverse_inertia;        // 1 / (0.4 m R^2) [1/(kg m2)]

  // Reorders every array: new slot k takes old slot order[k].
  void permute(const std::vector<std::uint32_t>& order);
  // Bytes held by every array.
  std::size_t memory_bytes() const;
};

}  // namespace dem
