#pragma once

#include "core/inline.h"
#include "core/lane_math.h"

namespace contact {

// Output of a normal model, read by the tangential and rolling models that follow it: of one
// contact (Real = double, NormalForce) or of four in lanes (LaneNormalForce).
template <class Real>
struct NormalForceOf {
  Real fn{};       // Fn, scalar normal force on i along n [N] (> 0 repulsive)
  Real kn{};       // normal stiffness [N/m]
  Real kt{};       // tangential stiffness [N/m]
  Real gamma_n{};  // normal damping [N s/m]
  Real gamma_t{};  // tangential damping [N s/m]
};
using NormalForce = NormalForceOf<double>;
#if DRUMIX_HAVE_LANES
using LaneNormalForce = NormalForceOf<drumix::lanes::Real>;
#endif

// The last step of every normal model, once it has set kn and γn: Fn = kn δ − γn v_n, and
// max(Fn, 0) with limit_force.
template <class Real>
DRUMIX_FORMULA void set_normal_force(NormalForceOf<Real>& f, Real delta, Real v_n,
                                     bool limit_force) noexcept {
  f.fn = f.kn * delta - f.gamma_n * v_n;
  if (limit_force)
    f.fn = drumix::lanes::select(f.fn < 0.0, drumix::lanes::splat_to<Real>(0.0), f.fn);
}

}  // namespace contact
