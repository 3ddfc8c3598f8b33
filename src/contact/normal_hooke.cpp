#include "contact/normal_hooke.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace contact {

void NormalHooke::check(const Params& params, const std::string& where) {
  const double v = params.characteristic_velocity;
  // LIGGGHTS requires V >= 1e-2 m/s in SI units; the negation also rejects NaN.
  if (!(v >= kMinCharacteristicVelocity) || !std::isfinite(v)) {
    std::ostringstream message;
    message << "contact: hooke needs a characteristic velocity >= " << kMinCharacteristicVelocity
            << " m/s, got " << v;
    throw drumix::Error(where, message.str());
  }
}

}  // namespace contact
