#pragma once

#include <cstdint>

#include "dem/engine_state.h"
#include "fnv_hash.h"

namespace bench {

// FNV-1a over every array of an engine's saved state (ids, positions, velocities, angular
// velocities, forces, torques, contact histories, the walls' work, the step): one number that two
// runs meant to be bit-identical (thread counts, builds, today's engine against stored golden
// data) must share.
inline std::uint64_t state_hash(const dem::EngineState& s) {
  FnvHash h;
  h.add_all(s.id);
  h.add_all(s.position);
  h.add_all(s.velocity);
  h.add_all(s.angular_velocity);
  h.add_all(s.force);
  h.add_all(s.torque);
  for (const auto& p : s.pair_histories) h.add(p.values.data(), sizeof p.values);
  for (const auto& w : s.wall_histories) h.add(w.values.data(), sizeof w.values);
  h.add(&s.work_by_walls, sizeof s.work_by_walls);
  h.add(&s.step, sizeof s.step);
  return h.value();
}

}  // namespace bench
