#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"

namespace fuzz {

// drumix's readers take file names: each input goes to one file in a folder of this process
// (under /dev/shm when it exists, so the writes cost little). `name` keeps the extension a
// reader may look at.
inline std::string write_input(const std::uint8_t* data, std::size_t size, const char* name) {
  static const std::filesystem::path folder = [] {
    const std::filesystem::path shm = "/dev/shm";
    const auto base = std::filesystem::exists(shm) ? shm : std::filesystem::temp_directory_path();
    auto dir = base / ("drumix-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return dir;
  }();
  const auto path = folder / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path.string();
}

// Runs `read`: drumix::Error is the documented answer to bad input; any other exception is a
// bug, reported and turned into a crash so that libFuzzer keeps the input.
template <typename Read>
int run(Read&& read) {
  try {
    read();
  } catch (const drumix::Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not a drumix::Error: %s\n", e.what());
    std::abort();
  }
  return 0;
}

}  // namespace fuzz
