#include "core/error.h"

#include <utility>

#include "core/printable.h"

namespace drumix {

namespace {
// Whole messages are capped far above any real one: the parts quoting input are cut where they
// are built (to ~200 characters); this only keeps a forgotten quote from flooding the terminal.
constexpr std::size_t kMaxMessageLength = 2000;

std::string join(const std::string& where, const std::string& message) {
  return where.empty() ? message : where + ": " + message;
}
}  // namespace

Error::Error(std::string where, std::string message, Kind kind)
    : std::runtime_error(
          join(printable(where, kMaxMessageLength), printable(message, kMaxMessageLength))),
      where_(std::move(where)),
      message_(printable(message, kMaxMessageLength)),
      kind_(kind) {}

Error Error::at_line(const std::string& file, std::size_t line, const std::string& message) {
  return Error(file + ":" + std::to_string(line), message);
}

}  // namespace drumix
