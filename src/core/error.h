#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace drumix {

// The project's one error type. Thrown at setup and I/O, never from an inner loop.
//
// `where` says which input is at fault, already formatted for the user: "FILE", "FILE:LINE" or
// "FILE: /json/path". The command-line front end prints "drumix: <where>: <message>" and exits 2
// for input errors.
class Error : public std::runtime_error {
 public:
  enum class Kind {
    kInput,     // bad input file, bad option: the user can fix it (exit 2)
    kInternal,  // a broken invariant: a bug in drumix
    kDiskFull,  // no room left where drumix writes (ENOSPC, EDQUOT, SQLITE_FULL): free space and
                // rerun (exit 1); the message is drumix::write_failure's
  };

  Error(std::string where, std::string message, Kind kind = Kind::kInput);

  const std::string& where() const { return where_; }
  const std::string& message() const { return message_; }
  Kind kind() const { return kind_; }

  // Input error located at a line of a text file.
  static Error at_line(const std::string& file, std::size_t line, const std::string& message);

 private:
  std::string where_;
  std::string message_;
  Kind kind_;
};

}  // namespace drumix
