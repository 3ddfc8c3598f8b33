#include "core/error.h"

#include <utility>

namespace drumix {

namespace {
std::string join(const std::string& where, const std::string& message) {
  return where.empty() ? message : where + ": " + message;
}
}  // namespace

Error::Error(std::string where, std::string message, Kind kind)
    : std::runtime_error(join(where, message)),
      where_(std::move(where)),
      message_(std::move(message)),
      kind_(kind) {}

Error Error::at_line(const std::string& file, std::size_t line, const std::string& message) {
  return Error(file + ":" + std::to_string(line), message);
}

}  // namespace drumix
