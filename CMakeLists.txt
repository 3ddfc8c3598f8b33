cmake_minimum_required(VERSION 3.25)
project(drumix VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DRUMIX_WERROR "Treat compiler warnings as errors" OFF)
option(DRUMIX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DRUMIX_BUILD_TESTS "Build the test suite" ON)
option(DRUMIX_LONG_TESTS "Build the long drum runs too (test labels physics, physics_full, integration)" ON)
option(DRUMIX_BUILD_BENCH "Build the benchmarks under bench/" ON)
option(DRUMIX_PCH "Precompile the tests' standard and third-party headers (GCC; cmake/DrumixModule.cmake)" ON)
option(DRUMIX_FUZZ "Build the libFuzzer targets under fuzz/ (clang only; the fuzz preset)" OFF)

# Every dependency is a Debian package (scripts/setup.sh installs them all).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(valijson REQUIRED)
find_package(fmt REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)
# Threads inside a job (dem/). GCC's libgomp always comes with the compiler; a compiler without
# OpenMP (clang without libomp, in the fuzzing build) builds a single-threaded engine.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  find_package(OpenMP REQUIRED COMPONENTS CXX)
else()
  find_package(OpenMP COMPONENTS CXX)
endif()
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Math's Student t (report/)

# Never fuse a multiply and an add: the lane code (src/core/lanes.h) must round as the scalar code
# does, and a build for a newer CPU (-march=native, or CMAKE_CXX_FLAGS with -mfma) would let GCC
# fuse one side and not the other. The baseline x86-64 and the lanes' AVX2 have no fused
# instructions, so this changes nothing in the default build. (For every target: each
# translation unit must see the same engine.)
add_compile_options(-ffp-contract=off)

# Warnings and sanitizers apply to drumix's own targets only, through this interface library.
add_library(drumix_build_flags INTERFACE)
target_compile_options(drumix_build_flags INTERFACE -Wall -Wextra -Wpedantic)
# The contact formulas are templates over their number type without a target attribute, and the
# lane arithmetic they call passes AVX vectors by value (src/core/lanes.h, DRUMIX_LANE_MATH). GCC
# notes that such a function, emitted out of line in baseline code, would pass them in memory;
# all of them are always inlined into AVX2 code, so the note is never true of drumix.
target_compile_options(drumix_build_flags INTERFACE -Wno-psabi)
# sqrt of a negative number never happens in drumix; without errno, GCC emits sqrtsd inline
# instead of a libm call guard. Results are unchanged (IEEE sqrt either way).
target_compile_options(drumix_build_flags INTERFACE -fno-math-errno)
if(DRUMIX_WERROR)
  target_compile_options(drumix_build_flags INTERFACE -Werror)
endif()
if(DRUMIX_SANITIZE)
  target_compile_options(drumix_build_flags INTERFACE -fsanitize=address,undefined
                                                      -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(drumix_build_flags INTERFACE -fsanitize=address,undefined)
  # GCC 12's flow analysis under -fsanitize reports std::variant/std::optional members as "maybe
  # uninitialized" where they are not (GCC bug 105562 and relatives); the Release build keeps
  # the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(drumix_build_flags INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()

if(DRUMIX_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DRUMIX_FUZZ needs clang (libFuzzer): use the fuzz preset (clang++-14)")
  endif()
  # Every drumix library is instrumented for coverage and checked by ASan and UBSan; the fuzz
  # targets add libFuzzer's main (fuzz/CMakeLists.txt).
  target_compile_options(drumix_build_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                                                      -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(drumix_build_flags INTERFACE -fsanitize=address,undefined)
endif()

include(cmake/DrumixModule.cmake)
add_subdirectory(src)

if(DRUMIX_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(DRUMIX_FUZZ)
  add_subdirectory(fuzz)
endif()

if(DRUMIX_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
