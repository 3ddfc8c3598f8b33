#!/usr/bin/env bash
# Runs the whole test suite: the Release build's tests, then the same tests built with
# AddressSanitizer + UndefinedBehaviorSanitizer (skip that pass with --no-sanitize).
# Builds first if needed (scripts/setup.sh installs the packages). Exit code: CTest's.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)

cmake --preset release >/dev/null
cmake --build --preset release
ctest --preset release -j "$jobs"

if [[ "${1:-}" != "--no-sanitize" ]]; then
  cmake --preset asan >/dev/null
  cmake --build --preset asan
  ctest --preset asan -j "$jobs"
fi
