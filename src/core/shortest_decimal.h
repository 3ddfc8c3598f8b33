#pragma once

#include <string>

namespace drumix {

// `value` in the shortest decimal text that reads back as the same double (std::to_chars:
// "0.1", "1e-05", "3"), as query results, messages and the report's summaries write reals.
std::string shortest_decimal(double value);

}  // namespace drumix
