#pragma once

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

#if DRUMIX_HAVE_LANES
// NormalForce of four contacts, one per lane.
struct LaneNormalForce {
  drumix::lanes::Real fn, kn, kt, gamma_n, gamma_t;
};
#endif

}  // namespace contact
