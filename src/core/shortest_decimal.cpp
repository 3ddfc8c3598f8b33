#include "core/shortest_decimal.h"

#include <array>
#include <charconv>

namespace drumix {

std::string shortest_decimal(double value) {
  std::array<char, 64> buffer{};
  const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return error == std::errc() ? std::string(buffer.data(), end) : std::to_string(value);
}

}  // namespace drumix
