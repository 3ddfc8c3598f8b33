#pragma once

#include <string>
#include <string_view>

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
  static constexpr std::string_view kName = "none";  // its LIGGGHTS name
  struct Params {};
  struct History {};

  static void check(const Params&, const std::string& = "") {}

  // The torque of one contact (Real = double) or of four in lanes: zero.
  template <class Real>
  DRUMIX_FORMULA static drumix::lanes::Vec3Of<Real> torque_of() noexcept {
    return drumix::lanes::zero_of<Real>();
  }

  DRUMIX_ALWAYS_INLINE static drumix::Vec3 torque(const Params&, const PairMaterial&,
                                                  const PairQuantities&, const NormalForce&,
                                                  const PairKinematics&, double, bool,
                                                  History&) noexcept {
    return torque_of<double>();
  }

#if DRUMIX_HAVE_LANES
  static constexpr bool kHasLanes = true;
  struct LaneHistory {};
  DRUMIX_LANES static LaneHistory load_lanes(const History* const*) noexcept { return {}; }
  DRUMIX_LANES static void store_lanes(const LaneHistory&, History* const*, const bool*) noexcept {}
  DRUMIX_LANE_MATH static drumix::lanes::Vec3 torque_lanes(
      const Params&, const PairMaterial* const*, const PairQuantities* const*,
      const LaneNormalForce&, const LanePairKinematics&, double, LaneHistory&) noexcept {
    return torque_of<drumix::lanes::Real>();
  }
#endif
};

}  // namespace contact
