#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace drumix {

// Text from an input file or the command line made safe to print in a message: control characters
// (escape sequences that would drive the terminal, NUL, CR) shown as \xNN, and anything past
// `max_length` characters cut off with a note of how much, so a 50 MB line never reaches stderr.
std::string printable(std::string_view text, std::size_t max_length = 200);

}  // namespace drumix
