#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace report {

// A report file's whole text (empty when it cannot be read: the assertions then say what is
// missing).
inline std::string read(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace report
