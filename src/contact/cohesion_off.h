#pragma once

#include <string>
#include <string_view>

#include "contact/kinematics.h"
#include "contact/pair_material.h"
#include "contact/pair_quantities.h"
#include "core/inline.h"
#include "core/lanes.h"

namespace contact {

// No cohesion (LIGGGHTS' default: no `cohesion` keyword). kActs is false, so ContactModel compiles
// the force code of the other three parts alone: no term is added, not even a zero, and a run
// without cohesion keeps its bits and its speed.
struct CohesionOff {
  static constexpr std::string_view kName = "off";
  static constexpr bool kActs = false;

  struct Params {};
  struct Coefficients {};

  static void check(const Params&, const std::string& = "") {}

  static Coefficients coefficients(const Params&, const PairMaterial&,
                                   const PairQuantities&) noexcept {
    return {};
  }

#if DRUMIX_HAVE_LANES
  static constexpr bool kHasLanes = true;
#endif
};

}  // namespace contact
