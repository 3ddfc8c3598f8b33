#include "study/library_folders.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string_view>

namespace study {

namespace fs = std::filesystem;

std::vector<std::string> library_folders(const std::string& file) {
  const fs::path here = fs::absolute(fs::path(file)).parent_path();
  std::vector<std::string> folders{here.string(), here.parent_path().string()};
  const char* path = std::getenv(kLibraryPathVariable);
  std::string_view rest = path != nullptr ? path : "";
  while (!rest.empty()) {
    const std::size_t end = std::min(rest.find(':'), rest.size());
    const std::string_view entry = rest.substr(0, end);
    rest.remove_prefix(std::min(end + 1, rest.size()));
    if (entry.empty()) continue;
    const std::string folder = fs::absolute(fs::path(entry)).lexically_normal().string();
    if (std::find(folders.begin(), folders.end(), folder) == folders.end()) {
      folders.push_back(folder);
    }
  }
  return folders;
}

}  // namespace study
