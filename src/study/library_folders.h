#pragma once

#include <string>
#include <vector>

namespace study {

// The environment variable that names further library folders: a list separated by ':', relative
// folders taken from the working folder, searched in its order.
inline constexpr const char* kLibraryPathVariable = "DRUMIX_LIBRARY_PATH";

// The folders a job or study file's named drums (drums/NAME.json), materials (materials/NAME.json)
// and packing table (calibration/packing.json) are looked up in, first to last: the file's own
// folder, the folder above it, then each folder of DRUMIX_LIBRARY_PATH. A file in jobs/ or in a
// folder of jobs/ finds the shipped library beside it; a file elsewhere names one by the variable
// (docs/formats.md). Absolute paths, each once.
std::vector<std::string> library_folders(const std::string& file);

}  // namespace study
