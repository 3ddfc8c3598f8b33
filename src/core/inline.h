#pragma once

// Forces inlining of the small functions of the engine's inner loop (contact kinematics and
// models). GCC otherwise keeps some of them out of line, which cost a third of the pair loop's
// time in the drum benchmark.
//
// Not under AddressSanitizer (the asan preset): there the forced inlining multiplies the
// instrumented force loops, one copy per call site and contact model, and made engine.cpp alone
// take a quarter of an hour to compile (50 s per model, 19 s without). GCC still inlines what it
// finds worth it; the results are the same bits either way (no contraction, -ffp-contract=off,
// and inlining keeps IEEE order), which the sanitized GoldenData and lane tests check.
#if defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__)
#define DRUMIX_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define DRUMIX_ALWAYS_INLINE inline
#endif

// The same for a lambda: written after its parameter list.
#if defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__)
#define DRUMIX_ALWAYS_INLINE_LAMBDA __attribute__((always_inline))
#else
#define DRUMIX_ALWAYS_INLINE_LAMBDA
#endif
