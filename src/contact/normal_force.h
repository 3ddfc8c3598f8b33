#pragma once

#include "core/inline.h"
#include "core/lanes.h"

namespace contact {

// Output of a normal model, read by the tangential and rolling models that follow it.
struct NormalForce {
  double fn = 0.0;       // Fn, scalar normal force on i along n [N] (> 0 repulsive)
  double kn = 0.0;       // normal stiffness [N/m]
  double kt = 0.0;       // tangential stiffness [N/m]
  double gamma_n = 0.0;  // normal damping [N s/m]
  double gamma_t = 0.0;  // tangential damping [N s/m]
};

// The last step of every normal model, once it has set kn and γn: Fn = kn δ − γn v_n, and
// max(Fn, 0) with limit_force.
DRUMIX_ALWAYS_INLINE void set_normal_force(NormalForce& f, double delta, double v_n,
                                           bool limit_force) noexcept {
  f.fn = f.kn * delta - f.gamma_n * v_n;
  if (limit_force && f.fn < 0.0) f.fn = 0.0;
}

#if DRUMIX_HAVE_LANES
// NormalForce of four contacts, one per lane.
struct LaneNormalForce {
  drumix::lanes::Real fn, kn, kt, gamma_n, gamma_t;
};

// set_normal_force on four contacts, bit for bit.
DRUMIX_LANES void set_normal_force(LaneNormalForce& f, drumix::lanes::Real delta,
                                   drumix::lanes::Real v_n, bool limit_force) noexcept {
  f.fn = f.kn * delta - f.gamma_n * v_n;
  if (limit_force) f.fn = drumix::lanes::select(f.fn < 0.0, drumix::lanes::splat(0.0), f.fn);
}
#endif

}  // namespace contact
