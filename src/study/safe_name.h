#pragma once

#include <string>

namespace study {

// Study and job names become folder names under results/ ("results/<study>/", "results/<job>/"),
// so a name must be one plain path component: letters, digits, '_', '-' and '.', at most
// kMaxNameLength characters, and neither "." nor ".." (which would put the results folder's
// files in results/ itself or beside it). Returns an empty string for a good name, else what is
// wrong with it.
inline constexpr std::size_t kMaxNameLength = 100;
std::string name_problem(const std::string& name);

}  // namespace study
