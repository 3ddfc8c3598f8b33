#include "study/safe_name.h"

namespace study {

std::string name_problem(const std::string& name) {
  if (name.empty()) return "the name is empty";
  if (name == "." || name == "..") {
    return "'" + name +
           "' is not a usable name: it names an existing folder, not a folder of its own under "
           "results/";
  }
  if (name.size() > kMaxNameLength) {
    return "the name has " + std::to_string(name.size()) + " characters; at most " +
           std::to_string(kMaxNameLength);
  }
  for (const char c : name) {
    const bool plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                       c == '_' || c == '-' || c == '.';
    if (!plain) {
      return "the name may hold only letters, digits, '_', '-' and '.' (it becomes a folder name)";
    }
  }
  return {};
}

}  // namespace study
