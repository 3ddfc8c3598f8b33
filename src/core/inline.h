#pragma once

// Forces inlining of the small functions of the engine's inner loop (contact kinematics and
// models). GCC otherwise keeps some of them out of line, which cost a third of the pair loop's
// time in the drum benchmark.
#if defined(__GNUC__)
#define DRUMIX_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define DRUMIX_ALWAYS_INLINE inline
#endif

// The same for a lambda: written after its parameter list.
#if defined(__GNUC__)
#define DRUMIX_ALWAYS_INLINE_LAMBDA __attribute__((always_inline))
#else
#define DRUMIX_ALWAYS_INLINE_LAMBDA
#endif
