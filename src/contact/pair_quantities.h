#pragma once

#include "core/inline.h"

namespace contact {

// Reduced quantities of one contact. Pair: R* = R_iR_j/(R_i+R_j), m* = m_im_j/(m_i+m_j). Wall
// (mesh and every primitive, curved or not): R* = R_i, m* = m_i. The radii themselves are read by
// the cohesion models, whose contact area is that of the two spheres (or sphere and plane).
struct PairQuantities {
  double r_eff = 0.0;            // R* [m]
  double m_eff = 0.0;            // m* [kg]
  double rolling_inertia = 0.0;  // I_r [kg m²], read only by rolling epsd
  double radius_i = 0.0;         // R_i [m]
  double radius_j = 0.0;         // R_j [m]; 0 for a wall
  bool wall = false;             // j is a wall
};

// R* [m] of two spheres.
inline double effective_radius(double r_i, double r_j) noexcept { return r_i * r_j / (r_i + r_j); }

// m* [kg] of two bodies.
inline double effective_mass(double m_i, double m_j) noexcept { return m_i * m_j / (m_i + m_j); }

// Pair rolling inertia for epsd, 3D: I_r = 1.4 (m_iR_i² · m_jR_j²)/(m_iR_i² + m_jR_j²) [kg m²].
inline double rolling_inertia(double r_i, double m_i, double r_j, double m_j) noexcept {
  const double a = m_i * r_i * r_i;
  const double b = m_j * r_j * r_j;
  return 1.4 * a * b / (a + b);
}

// Wall rolling inertia for epsd, 3D: I_r = 1.4 m_i R_i² [kg m²].
inline double wall_rolling_inertia(double r_i, double m_i) noexcept {
  return 1.4 * m_i * r_i * r_i;
}

// Sphere i [radius m, mass kg] against sphere j.
inline PairQuantities pair_quantities(double r_i, double m_i, double r_j, double m_j) noexcept {
  return {effective_radius(r_i, r_j),
          effective_mass(m_i, m_j),
          rolling_inertia(r_i, m_i, r_j, m_j),
          r_i,
          r_j,
          false};
}

// Sphere i against a wall: no curvature, the wall is infinitely heavy.
inline PairQuantities wall_quantities(double r_i, double m_i) noexcept {
  return {r_i, m_i, wall_rolling_inertia(r_i, m_i), r_i, 0.0, true};
}

// Lever arm c = R − δ/2 [m] from a centre to the contact point; walls use it too (LIGGGHTS),
// although the wall surface lies at R − δ. Of one contact (Real = double) or of four in lanes.
template <class Real>
DRUMIX_FORMULA Real lever_arm(Real radius, Real delta) noexcept {
  return radius - 0.5 * delta;
}

}  // namespace contact
