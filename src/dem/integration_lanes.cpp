#include "dem/integration_lanes.h"

#if DRUMIX_HAVE_LANES

namespace dem {
namespace {

using drumix::lanes::Real;

// Three registers of four consecutive 3-vectors (x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3).
struct Packed {
  Real r[3];
};

DRUMIX_LANES Packed load_packed(const double* p) {
  return {{_mm256_loadu_pd(p), _mm256_loadu_pd(p + 4), _mm256_loadu_pd(p + 8)}};
}
DRUMIX_LANES void store_packed(double* p, const Packed& v) {
  _mm256_storeu_pd(p, v.r[0]);
  _mm256_storeu_pd(p + 4, v.r[1]);
  _mm256_storeu_pd(p + 8, v.r[2]);
}

// A per-bead factor (a b c d) spread over the packed components: (a a a b | b b c c | c d d d).
DRUMIX_LANES Packed spread(Real s) {
  return {{_mm256_permute4x64_pd(s, 0x40), _mm256_permute4x64_pd(s, 0xA5),
           _mm256_permute4x64_pd(s, 0xFE)}};
}

// The half kick of beads i .. i + 3: v += (half · m⁻¹) · f per component, each product rounded
// before the sum, as the scalar v += half * inverse * f; returns the new v.
DRUMIX_LANES Packed kick(double* velocity, const double* inverse, const double* force, Real half,
                         std::size_t i) {
  const Packed scale = spread(half * _mm256_loadu_pd(inverse + i));
  const Packed f = load_packed(force + 3 * i);
  Packed v = load_packed(velocity + 3 * i);
  for (int k = 0; k < 3; ++k) v.r[k] = v.r[k] + scale.r[k] * f.r[k];
  store_packed(velocity + 3 * i, v);
  return v;
}

// The packed components by coordinate: (x0 x1 x2 x3), (y0 ..), (z0 ..).
DRUMIX_LANES drumix::lanes::Vec3 unpack(const Packed& p) {
  // __builtin_shufflevector: GCC 12 and clang both have it (clang has no __builtin_shuffle).
  const Real x = __builtin_shufflevector(__builtin_shufflevector(p.r[0], p.r[1], 0, 3, 6, 7),
                                         p.r[2], 0, 1, 2, 5);
  const Real y = __builtin_shufflevector(__builtin_shufflevector(p.r[0], p.r[1], 1, 4, 7, 7),
                                         p.r[2], 0, 1, 2, 6);
  const Real z = __builtin_shufflevector(__builtin_shufflevector(p.r[0], p.r[1], 2, 5, 5, 5),
                                         p.r[2], 0, 1, 4, 7);
  return {x, y, z};
}

}  // namespace

DRUMIX_LANES_ENTRY Displacement kick_drift_lanes(const IntegrationArrays& a, std::size_t first,
                                                 std::size_t last, double half, double dt) {
  const Real half_lanes = drumix::lanes::splat(half);
  const Real dt_lanes = drumix::lanes::splat(dt);
  Real max_sq = drumix::lanes::splat(0.0);
  Real sum_sq = drumix::lanes::splat(0.0);
  for (std::size_t i = first; i < last; i += 4) {
    const std::size_t c = 3 * i;
    const Packed v = kick(a.velocity, a.inverse_mass, a.force, half_lanes, i);
    Packed x = load_packed(a.position + c);
    for (int k = 0; k < 3; ++k) x.r[k] = x.r[k] + dt_lanes * v.r[k];
    store_packed(a.position + c, x);
    kick(a.angular_velocity, a.inverse_inertia, a.torque, half_lanes, i);
    const Packed zero{{_mm256_setzero_pd(), _mm256_setzero_pd(), _mm256_setzero_pd()}};
    store_packed(a.force + c, zero);
    store_packed(a.torque + c, zero);

    const drumix::lanes::Vec3 p = unpack(x);
    const drumix::lanes::Vec3 b = unpack(load_packed(a.position_at_build + c));
    const drumix::lanes::Vec3 d{p.x - b.x, p.y - b.y, p.z - b.z};
    const Real moved_sq = drumix::lanes::squared_norm(d);
    // As std::max in the scalar loop, a NaN never replaces the maximum (the sum keeps it).
    max_sq = drumix::lanes::select(moved_sq > max_sq, moved_sq, max_sq);
    sum_sq = sum_sq + moved_sq;

    const drumix::lanes::Rows spheres =
        drumix::lanes::transpose(drumix::lanes::Quad{p.x, p.y, p.z, _mm256_loadu_pd(a.radius + i)});
    for (int l = 0; l < drumix::lanes::kWidth; ++l) {
      _mm256_store_pd(&a.spheres[i + static_cast<std::size_t>(l)].x, spheres.row[l]);
    }
  }
  Displacement out;
  for (int l = 0; l < drumix::lanes::kWidth; ++l) {
    if (max_sq[l] > out.max_sq) out.max_sq = max_sq[l];
    out.sum_sq += sum_sq[l];
  }
  return out;
}

DRUMIX_LANES_ENTRY void kick_lanes(const IntegrationArrays& a, std::size_t first, std::size_t last,
                                   double half) {
  const Real half_lanes = drumix::lanes::splat(half);
  for (std::size_t i = first; i < last; i += 4) {
    kick(a.velocity, a.inverse_mass, a.force, half_lanes, i);
    kick(a.angular_velocity, a.inverse_inertia, a.torque, half_lanes, i);
  }
}

}  // namespace dem

#endif  // DRUMIX_HAVE_LANES
