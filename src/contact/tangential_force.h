#pragma once

#include "core/inline.h"
#include "core/lane_math.h"
#include "core/vec3.h"

namespace contact {

// Output of a tangential model, of one contact (Real = double, TangentialForce) or of four in
// lanes (LaneTangentialForce). i gets +force and torque_i; j gets −force and torque_j, with
// torque_i = −c_i n × F_t and torque_j = −c_j n × F_t [N m]. A wall contact updates only i.
template <class Real>
struct TangentialForceOf {
  drumix::lanes::Vec3Of<Real> force = drumix::lanes::zero_of<Real>();     // F_t on i [N]
  drumix::lanes::Vec3Of<Real> torque_i = drumix::lanes::zero_of<Real>();  // [N m]
  drumix::lanes::Vec3Of<Real> torque_j = drumix::lanes::zero_of<Real>();  // [N m]
};
using TangentialForce = TangentialForceOf<double>;
#if DRUMIX_HAVE_LANES
using LaneTangentialForce = TangentialForceOf<drumix::lanes::Real>;
#endif

// Fills both torques of `f` from its force and the lever arms c_i, c_j [m] along the unit normal n.
template <class Real>
DRUMIX_FORMULA void add_tangential_torques(const drumix::lanes::Vec3Of<Real>& n, Real c_i, Real c_j,
                                           TangentialForceOf<Real>& f) noexcept {
  const drumix::lanes::Vec3Of<Real> n_cross_f = drumix::lanes::cross(n, f.force);
  f.torque_i = -c_i * n_cross_f;
  f.torque_j = -c_j * n_cross_f;
}

}  // namespace contact
