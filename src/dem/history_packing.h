#pragma once

#include <algorithm>
#include <array>

#include "core/vec3.h"

namespace dem::detail {

// History <-> six plain numbers (ξ, then the rolling spring torque), for the engine state.
template <class History>
std::array<double, 6> pack_history(const History& h) {
  std::array<double, 6> v{};
  if constexpr (requires { h.tangential.xi; }) {
    for (int d = 0; d < 3; ++d) v[d] = h.tangential.xi[d];
  }
  if constexpr (requires { h.rolling.torque; }) {
    for (int d = 0; d < 3; ++d) v[3 + d] = h.rolling.torque[d];
  }
  return v;
}
template <class History>
History unpack_history(const std::array<double, 6>& v) {
  History h{};
  if constexpr (requires { h.tangential.xi; }) {
    h.tangential.xi = drumix::Vec3(v[0], v[1], v[2]);
  }
  if constexpr (requires { h.rolling.torque; }) {
    h.rolling.torque = drumix::Vec3(v[3], v[4], v[5]);
  }
  return h;
}
template <class History>
bool is_zero(const History& h) {
  const auto v = pack_history(h);
  return std::all_of(v.begin(), v.end(), [](double x) { return x == 0.0; });
}

}  // namespace dem::detail
