#pragma once

// OpenMP directives that vanish when the compiler builds without OpenMP (the fuzzing build with
// clang, say): the loops then run on one thread and give the same results, which the engine's
// design guarantees for every thread count anyway.
#if defined(_OPENMP)
#include <omp.h>
#define DRUMIX_OMP(directive) _Pragma(#directive)
#else
#define DRUMIX_OMP(directive)
#endif

namespace drumix {

// The number of threads a parallel region may use on this machine (1 without OpenMP).
inline int hardware_threads() {
#if defined(_OPENMP)
  return omp_get_num_procs();
#else
  return 1;
#endif
}

// In a parallel region: this thread's number and the team's size (0 and 1 without OpenMP).
inline int thread_index() {
#if defined(_OPENMP)
  return omp_get_thread_num();
#else
  return 0;
#endif
}
inline int team_size() {
#if defined(_OPENMP)
  return omp_get_num_threads();
#else
  return 1;
#endif
}

// Whether this build can run a parallel region on more than one thread.
constexpr bool kHaveThreads =
#if defined(_OPENMP)
    true;
#else
    false;
#endif

}  // namespace drumix
