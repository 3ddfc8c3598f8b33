#pragma once

// Four contacts at once: the arithmetic of the contact models on AVX2 registers of four doubles,
// with exactly the IEEE operations, in exactly the order, of the scalar code (drumix::Vec3 is
// Eigen's, whose dot products sum left to right, (x0 y0 + x1 y1) + x2 y2, and whose cross product
// is y0 z1 - y1 z0 per component). Every lane therefore gives the scalar result bit for bit, and
// a run with lanes is the same run as one without (the determinism the engine promises). The
// contact formulas are written once, as templates over their number type (core/lane_math.h), so
// the lane code and the scalar code are one source.
//
// Only AVX2 is enabled, never FMA: a fused multiply-add rounds once where the scalar code rounds
// twice, and the bits would change (the build also passes -ffp-contract=off, so that no flag
// such as -march=native lets the compiler fuse either side). The functions carry the "avx2"
// target attribute, so the rest of the program stays built for the baseline x86-64 and a
// machine without AVX2 runs the scalar code (the engine asks the CPU at start). Builds for other
// processors have no lanes. (Eight lanes of AVX-512 were tried on 2026-12-18 on this project's
// AMD EPYC (Zen 5), bit-identical, and stepped the drum no faster than these four.)

#include <array>
#include <cstdint>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define DRUMIX_HAVE_LANES 1
#else
#define DRUMIX_HAVE_LANES 0
#endif

namespace drumix::lanes {

// Whether this build has the lane code, and whether this CPU can run it.
constexpr bool kBuilt = DRUMIX_HAVE_LANES;
inline bool cpu_has_lanes() {
#if DRUMIX_HAVE_LANES
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

}  // namespace drumix::lanes

#if DRUMIX_HAVE_LANES

// Every function that touches a lane register: AVX2 code, inlined into its caller (which must be
// AVX2 code too: a function with this attribute cannot be called from baseline code).
#define DRUMIX_LANES inline __attribute__((target("avx2"), always_inline))
// The outermost lane function, called from baseline code after cpu_has_lanes().
#define DRUMIX_LANES_ENTRY __attribute__((target("avx2"), noinline))
// The lane arithmetic that a contact formula is written in (core/lane_math.h): inlined, and
// without the target attribute, so that a formula written once as a template over its number
// type, itself without the attribute, may call it and be inlined into lane code. These functions
// use GCC's vector extensions and the AVX builtins themselves, not the _mm256 wrappers (those
// carry target("avx") and cannot be inlined into a function without it); they are expanded only
// where inlined into DRUMIX_LANES code, and a call from baseline code fails to compile. Their
// vector arguments are what -Wno-psabi (CMakeLists.txt) is for: nothing here is ever called out
// of line.
#define DRUMIX_LANE_MATH inline __attribute__((always_inline))

namespace drumix::lanes {

constexpr int kWidth = 4;
// GCC's vector extensions: + - * / and comparisons act lane by lane, with IEEE semantics.
using Real = double __attribute__((vector_size(32)));
using Mask = std::int64_t __attribute__((vector_size(32)));  // -1 (true) or 0 per lane

DRUMIX_LANE_MATH Real splat(double s) { return Real{s, s, s, s}; }
DRUMIX_LANE_MATH Real sqrt(Real x) { return __builtin_ia32_sqrtpd256(x); }
// |x|: the sign bit cleared, as std::abs does.
DRUMIX_LANE_MATH Real abs(Real x) {
  const std::int64_t magnitude = 0x7fffffffffffffff;
  return reinterpret_cast<Real>(reinterpret_cast<Mask>(x) & magnitude);
}
// a where the mask is true, else b.
DRUMIX_LANE_MATH Real select(Mask m, Real a, Real b) { return m ? a : b; }
DRUMIX_LANE_MATH bool any(Mask m) {
  return __builtin_ia32_movmskpd256(reinterpret_cast<Real>(m)) != 0;
}
DRUMIX_LANE_MATH bool all(Mask m) {
  return __builtin_ia32_movmskpd256(reinterpret_cast<Real>(m)) == 0xf;
}

// A 3-vector per lane, laid out by component.
struct Vec3 {
  Real x, y, z;
};

DRUMIX_LANE_MATH Vec3 operator+(const Vec3& a, const Vec3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
DRUMIX_LANE_MATH Vec3 operator-(const Vec3& a, const Vec3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
DRUMIX_LANE_MATH Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
DRUMIX_LANE_MATH Vec3 operator*(Real s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
DRUMIX_LANE_MATH Vec3 operator*(const Vec3& a, Real s) { return {a.x * s, a.y * s, a.z * s}; }
DRUMIX_LANE_MATH Vec3 operator/(const Vec3& a, Real s) { return {a.x / s, a.y / s, a.z / s}; }
// Eigen's order: (a0 b0 + a1 b1) + a2 b2.
DRUMIX_LANE_MATH Real dot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
DRUMIX_LANE_MATH Real squared_norm(const Vec3& a) { return a.x * a.x + a.y * a.y + a.z * a.z; }
DRUMIX_LANE_MATH Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
DRUMIX_LANE_MATH Vec3 select(Mask m, const Vec3& a, const Vec3& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}
DRUMIX_LANE_MATH Vec3 zero_vec3() { return {splat(0.0), splat(0.0), splat(0.0)}; }

// One double of each lane's record: field `member` of *records[l].
template <class Record>
DRUMIX_LANE_MATH Real gather(const Record* const* records, double Record::*member) {
  return Real{records[0]->*member, records[1]->*member, records[2]->*member, records[3]->*member};
}

// Lane l of each component.
DRUMIX_LANES void store_lane(const Vec3& v, int l, double* out) {
  out[0] = v.x[l];
  out[1] = v.y[l];
  out[2] = v.z[l];
}

// The 3-vectors at p[0..3] (x, y, z at p[l][0..2]) as a lane Vec3: four masked loads and a 4x4
// transpose, instead of twelve scalar loads and inserts.
DRUMIX_LANES Vec3 gather_vec3(const double* const* p) {
  // A masked load reads x, y, z only, so the vector may be the last thing in its array.
  const __m256i first_three = _mm256_setr_epi64x(-1, -1, -1, 0);
  const __m256d r0 = _mm256_maskload_pd(p[0], first_three);
  const __m256d r1 = _mm256_maskload_pd(p[1], first_three);
  const __m256d r2 = _mm256_maskload_pd(p[2], first_three);
  const __m256d r3 = _mm256_maskload_pd(p[3], first_three);
  // r_l = (x_l, y_l, z_l, 0): transpose to x = (x0..x3), y, z.
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1);  // x0 x1 z0 z1
  const __m256d t1 = _mm256_unpackhi_pd(r0, r1);  // y0 y1 0 0
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3);  // x2 x3 z2 z3
  const __m256d t3 = _mm256_unpackhi_pd(r2, r3);  // y2 y3 0 0
  Vec3 v;
  v.x = _mm256_permute2f128_pd(t0, t2, 0x20);  // x0 x1 x2 x3
  v.y = _mm256_permute2f128_pd(t1, t3, 0x20);  // y0 y1 y2 y3
  v.z = _mm256_permute2f128_pd(t0, t2, 0x31);  // z0 z1 z2 z3
  return v;
}

// Four 32-byte records of four doubles (p[l], 32-byte aligned) by field: w is the fourth.
struct Quad {
  Real x, y, z, w;
};
DRUMIX_LANES Quad gather_quad(const double* const* p) {
  const __m256d r0 = _mm256_load_pd(p[0]);
  const __m256d r1 = _mm256_load_pd(p[1]);
  const __m256d r2 = _mm256_load_pd(p[2]);
  const __m256d r3 = _mm256_load_pd(p[3]);
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1);  // x0 x1 z0 z1
  const __m256d t1 = _mm256_unpackhi_pd(r0, r1);  // y0 y1 w0 w1
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3);  // x2 x3 z2 z3
  const __m256d t3 = _mm256_unpackhi_pd(r2, r3);  // y2 y3 w2 w3
  Quad q;
  q.x = _mm256_permute2f128_pd(t0, t2, 0x20);
  q.y = _mm256_permute2f128_pd(t1, t3, 0x20);
  q.z = _mm256_permute2f128_pd(t0, t2, 0x31);
  q.w = _mm256_permute2f128_pd(t1, t3, 0x31);
  return q;
}
// Lane l's bit of the mask at bit l.
DRUMIX_LANES unsigned bits(Mask m) {
  return static_cast<unsigned>(_mm256_movemask_pd(reinterpret_cast<Real>(m)));
}

// The inverse of gather_quad: row l = (x_l, y_l, z_l, w_l).
struct Rows {
  Real row[kWidth];
};
DRUMIX_LANES Rows transpose(const Quad& q) {
  const __m256d t0 = _mm256_unpacklo_pd(q.x, q.y);  // x0 y0 x2 y2
  const __m256d t1 = _mm256_unpackhi_pd(q.x, q.y);  // x1 y1 x3 y3
  const __m256d t2 = _mm256_unpacklo_pd(q.z, q.w);  // z0 w0 z2 w2
  const __m256d t3 = _mm256_unpackhi_pd(q.z, q.w);  // z1 w1 z3 w3
  Rows r;
  r.row[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  r.row[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  r.row[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  r.row[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
  return r;
}
// The inverse of gather_vec3: row l = (x_l, y_l, z_l, 0).
DRUMIX_LANES Rows transpose(const Vec3& v) { return transpose(Quad{v.x, v.y, v.z, splat(0.0)}); }
// x, y, z of a row into p[0..2] (p[3] untouched).
DRUMIX_LANES void store_xyz(double* p, Real row) {
  _mm_storeu_pd(p, _mm256_castpd256_pd128(row));
  _mm_store_sd(p + 2, _mm256_extractf128_pd(row, 1));
}

// Four 32-bit words, and the words of the lanes set in a 4-bit mask (bit l: lane l) packed to
// the front in lane order, the rest zero: a branch-free way to append the lanes that pass a
// test to a list (store all four, advance by kLanesSet[mask]).
DRUMIX_LANES __m128i load_words(const std::uint32_t* p) {
  return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
}
DRUMIX_LANES void store_words(std::uint32_t* p, __m128i words) {
  _mm_storeu_si128(reinterpret_cast<__m128i*>(p), words);
}
// The byte shuffle of pack_words for each mask.
struct alignas(16) PackControl {
  std::uint8_t byte[16];
};
inline constexpr std::array<PackControl, 16> kPackControls = [] {
  std::array<PackControl, 16> controls{};
  for (unsigned mask = 0; mask < 16; ++mask) {
    unsigned out = 0;
    for (unsigned l = 0; l < 4; ++l) {
      if (!(mask >> l & 1u)) continue;
      for (unsigned b = 0; b < 4; ++b)
        controls[mask].byte[4 * out + b] = static_cast<std::uint8_t>(4 * l + b);
      ++out;
    }
    for (unsigned b = 4 * out; b < 16; ++b) controls[mask].byte[b] = 0x80;  // a zero byte
  }
  return controls;
}();
inline constexpr std::array<std::uint8_t, 16> kLanesSet = {0, 1, 1, 2, 1, 2, 2, 3,
                                                           1, 2, 2, 3, 2, 3, 3, 4};
DRUMIX_LANES __m128i pack_words(__m128i words, unsigned mask) {
  return _mm_shuffle_epi8(
      words, _mm_load_si128(reinterpret_cast<const __m128i*>(kPackControls[mask].byte)));
}

}  // namespace drumix::lanes

#endif  // DRUMIX_HAVE_LANES
