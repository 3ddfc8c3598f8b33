#pragma once

#include <string>
#include <vector>

namespace study {

// The environment variable that names further library folders: a list separated by ':', relative
// folders taken from the working folder, searched in its order.
inline constexpr const char* kLibraryPathVariable = "DRUMIX_LIBRARY_PATH";

// The folders a job or study file's named drums (drums/NAME.json), materials (materials/NAME.json)
// and packing table (calibration/packing.json) are looked up in, first to last: the file's own
// folder, the folder above it, each folder of DRUMIX_LIBRARY_PATH, then the library shipped with
// the running program (the checkout's jobs/ beside the build/ folder holding it), where it exists.
// So a file anywhere finds the shipped drums, and the variable puts a library of one's own ahead
// of them (docs/formats.md). Absolute paths, each once.
std::vector<std::string> library_folders(const std::string& file);

}  // namespace study
