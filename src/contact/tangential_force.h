#pragma once

#include "core/inline.h"
#include "core/lanes.h"
#include "core/vec3.h"

namespace contact {

// Output of a tangential model. i gets +force and torque_i; j gets −force and torque_j, with
// torque_i = −c_i n × F_t and torque_j = −c_j n × F_t [N m]. A wall contact updates only i.
struct TangentialForce {
  drumix::Vec3 force = drumix::Vec3::Zero();     // F_t on i [N]
  drumix::Vec3 torque_i = drumix::Vec3::Zero();  // [N m]
  drumix::Vec3 torque_j = drumix::Vec3::Zero();  // [N m]
};

#if DRUMIX_HAVE_LANES
// TangentialForce of four contacts, one per lane.
struct LaneTangentialForce {
  drumix::lanes::Vec3 force, torque_i, torque_j;
};
#endif

// Fills both torques of `f` from its force and the lever arms c_i, c_j [m] along the unit normal n.
DRUMIX_ALWAYS_INLINE void add_tangential_torques(const drumix::Vec3& n, double c_i, double c_j,
                                                 TangentialForce& f) noexcept {
  const drumix::Vec3 n_cross_f = n.cross(f.force);
  f.torque_i = -c_i * n_cross_f;
  f.torque_j = -c_j * n_cross_f;
}

}  // namespace contact
