#pragma once

namespace drumix {

// Version of the program, reported by `drumix --version`.
inline constexpr const char* kVersion = "0.1.0";

// Version of the `drumix index --json` output; bump on any incompatible change of its shape.
inline constexpr int kIndexJsonVersion = 1;

}  // namespace drumix
