#pragma once

// The arithmetic a contact formula is written in, for a number type Real that is one double (the
// scalar code, one contact) or drumix::lanes::Real (four contacts in AVX2 lanes, core/lanes.h).
// A formula is then written once, as a template over Real, and each instantiation does exactly
// the IEEE operations of the other in the same order: a lane gives the scalar result bit for bit.
//
// Conditionals on data are selects: select(m, a, b) is m ? a : b, lane by lane. For one double a
// select is the ?: it replaces (GCC folds it where the condition is known, as inside an
// `if (any(m))`), so the scalar code keeps its branches and its speed. any(m) and all(m) let a
// formula skip work no lane needs, and a scalar return early.
//
// Vectors are drumix::Vec3 (Eigen) for one lane and lanes::Vec3 for four; dot, squared_norm and
// cross call Eigen's for one lane, whose order of operations lanes.h follows.

#include <array>
#include <cmath>
#include <type_traits>

#include "core/inline.h"
#include "core/lanes.h"
#include "core/vec3.h"

namespace drumix::lanes {

// One double: one lane.
DRUMIX_ALWAYS_INLINE double sqrt(double x) noexcept { return std::sqrt(x); }
DRUMIX_ALWAYS_INLINE double abs(double x) noexcept { return std::abs(x); }
DRUMIX_ALWAYS_INLINE double select(bool m, double a, double b) noexcept { return m ? a : b; }
DRUMIX_ALWAYS_INLINE drumix::Vec3 select(bool m, const drumix::Vec3& a,
                                         const drumix::Vec3& b) noexcept {
  return m ? a : b;
}
DRUMIX_ALWAYS_INLINE bool any(bool m) noexcept { return m; }
DRUMIX_ALWAYS_INLINE bool all(bool m) noexcept { return m; }
DRUMIX_ALWAYS_INLINE double dot(const drumix::Vec3& a, const drumix::Vec3& b) noexcept {
  return a.dot(b);
}
DRUMIX_ALWAYS_INLINE double squared_norm(const drumix::Vec3& a) noexcept { return a.squaredNorm(); }
DRUMIX_ALWAYS_INLINE drumix::Vec3 cross(const drumix::Vec3& a, const drumix::Vec3& b) noexcept {
  return a.cross(b);
}
// Field `member` of the one record (the lane form takes one record per lane).
template <class Record>
DRUMIX_ALWAYS_INLINE double gather(const Record& record, double Record::*member) noexcept {
  return record.*member;
}

// Field `member` of the one record, and of each lane's (an array of kWidth pointers).
template <class Record, class Field>
DRUMIX_ALWAYS_INLINE const Field& member(const Record& record, Field Record::*field) noexcept {
  return record.*field;
}
#if DRUMIX_HAVE_LANES
template <class Record, class Field>
DRUMIX_LANE_MATH std::array<const Field*, kWidth> member(const Record* const* records,
                                                         Field Record::*field) noexcept {
  return {&(records[0]->*field), &(records[1]->*field), &(records[2]->*field),
          &(records[3]->*field)};
}
#endif

// The types and constants of a Real.
template <class Real>
struct Number;
template <>
struct Number<double> {
  using Vec3 = drumix::Vec3;
  static constexpr bool kOneLane = true;
  DRUMIX_ALWAYS_INLINE static double splat(double s) noexcept { return s; }
  DRUMIX_ALWAYS_INLINE static drumix::Vec3 zero_vec3() noexcept { return drumix::Vec3::Zero(); }
};
#if DRUMIX_HAVE_LANES
template <>
struct Number<Real> {
  using Vec3 = lanes::Vec3;
  static constexpr bool kOneLane = false;
  DRUMIX_LANE_MATH static Real splat(double s) noexcept { return lanes::splat(s); }
  DRUMIX_LANE_MATH static Vec3 zero_vec3() noexcept { return lanes::zero_vec3(); }
};
#endif

// The 3-vector of a Real: drumix::Vec3 for a double, lanes::Vec3 for four lanes.
template <class Real>
using Vec3Of = typename Number<Real>::Vec3;
// s in every lane.
template <class Real>
DRUMIX_FORMULA Real splat_to(double s) noexcept {
  return Number<Real>::splat(s);
}
// The zero vector of a Real.
template <class Real>
DRUMIX_FORMULA Vec3Of<Real> zero_of() noexcept {
  return Number<Real>::zero_vec3();
}

}  // namespace drumix::lanes
