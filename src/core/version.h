#pragma once

namespace drumix {

// Version of the program, reported by `drumix --version`.
inline constexpr const char* kVersion = "0.1.0";

// Version of the `drumix index --json` output; bump on any incompatible change of its shape.
inline constexpr int kIndexJsonVersion = 1;

}  // namespace drumix

namespace drumix {

// Version of the physics: the engine's models, the drum protocol and the sampling. Hashed into
// every job id, so that a change of physics gives new jobs and old results are never reused for
// them. Bump it with any change that alters a job's numbers.
inline constexpr const char* kModelVersion = "drumix-model-2";

}  // namespace drumix
