#include "study/library_folders.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string_view>

namespace study {

namespace fs = std::filesystem;

namespace {

// The library shipped beside the running program: a checkout's build/drumix has jobs/ one folder
// up. Found from the program itself, never from where it was built, so a moved checkout still
// finds it, and a program copied elsewhere finds none rather than a stale tree.
std::optional<fs::path> shipped_library() {
  std::error_code error;
  const fs::path program = fs::read_symlink("/proc/self/exe", error);
  if (error) return std::nullopt;
  const fs::path folder = program.parent_path().parent_path() / "jobs";
  if (!fs::is_directory(folder / "drums", error)) return std::nullopt;
  return folder.lexically_normal();
}

}  // namespace

std::vector<std::string> library_folders(const std::string& file) {
  const fs::path here = fs::absolute(fs::path(file)).parent_path();
  std::vector<std::string> folders{here.string(), here.parent_path().string()};
  const auto add = [&](const fs::path& folder) {
    const std::string name = folder.string();
    if (std::find(folders.begin(), folders.end(), name) == folders.end()) folders.push_back(name);
  };
  const char* path = std::getenv(kLibraryPathVariable);
  std::string_view rest = path != nullptr ? path : "";
  while (!rest.empty()) {
    const std::size_t end = std::min(rest.find(':'), rest.size());
    const std::string_view entry = rest.substr(0, end);
    rest.remove_prefix(std::min(end + 1, rest.size()));
    if (entry.empty()) continue;
    add(fs::absolute(fs::path(entry)).lexically_normal());
  }
  // The program does not move while it runs: one look for every file it resolves.
  static const std::optional<fs::path> shipped = shipped_library();
  if (shipped) add(*shipped);
  return folders;
}

}  // namespace study
