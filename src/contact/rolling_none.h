#pragma once

#include <string>

#include "contact/kinematics.h"
#include "contact/normal_force.h"
#include "contact/pair_material.h"
#include "contact/pair_quantities.h"
#include "core/inline.h"
#include "core/vec3.h"

namespace contact {

// rolling_friction none: no rolling torque. Same interface as the other rolling models: particle i
// receives −T and j receives +T [N m].
struct RollingNone {
  struct Params {};
  struct History {};

  static void check(const Params&, const std::string& = "") {}

  DRUMIX_ALWAYS_INLINE static drumix::Vec3 torque(const Params&, const PairMaterial&,
                                                  const PairQuantities&, const NormalForce&,
                                                  const PairKinematics&, double, bool,
                                                  History&) noexcept {
    return drumix::Vec3::Zero();
  }
};

}  // namespace contact
