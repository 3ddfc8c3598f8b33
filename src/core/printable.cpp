#include "core/printable.h"

#include <cstdio>

namespace drumix {

std::string printable(std::string_view text, std::size_t max_length) {
  std::string out;
  const std::size_t shown = text.size() > max_length ? max_length : text.size();
  out.reserve(shown + 32);
  for (std::size_t k = 0; k < shown; ++k) {
    const auto c = static_cast<unsigned char>(text[k]);
    if (c < 0x20 || c == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
      out += escaped;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (shown < text.size()) {
    out += "... (" + std::to_string(text.size() - shown) + " more characters)";
  }
  return out;
}

}  // namespace drumix
