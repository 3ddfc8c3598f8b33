#pragma once

#include <cstdint>

namespace study {

// Upper bounds on what one drum job may ask for, checked by every loader (and so by `drumix
// validate` and `drumix plan`) before anything runs. Each lies far beyond any sensible job of a
// drum study (the reference study rotates 75 s of ~30 000 beads with ~2e6 steps), so it only
// stops a typo (a duration in milliseconds taken as seconds, a time step a thousand times too
// small) from becoming a job that would run for years. Documented in docs/limits.md.
struct JobLimits {
  static constexpr double kMaxRotationSeconds = 3600.0;   // rotation.duration [s]
  static constexpr double kMaxProtocolSeconds = 60.0;     // protocol.fill_time, settle_time [s]
  static constexpr std::uint64_t kMaxBeads = 10'000'000;  // both species together
  static constexpr std::uint64_t kMaxSteps = 2'000'000'000;
  static constexpr std::uint64_t kMaxSampleTimes = 1'000'000;
  // Each snapshot is written and flushed to disk: 1e-9 s between them would write one a step.
  static constexpr std::uint64_t kMaxSnapshots = 10'000;
  // 1000 rpm turns the study's drum at a Froude number of ~150, far into centrifuging.
  static constexpr double kMaxRpm = 1000.0;
  // The time step against the smallest bead's Rayleigh time: above 1 no step is stable; below
  // 1/1000 a contact lasts tens of thousands of steps, which buys no accuracy.
  static constexpr double kMinRayleighFraction = 1e-3;
};

}  // namespace study
