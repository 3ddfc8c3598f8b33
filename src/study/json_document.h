#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace study {

// A JSON input file, parsed and checked against one of drumix's schemas. Every error names the
// file, the JSON pointer of the offending value and the problem: "FILE: /walls/0/plane: ...".
struct JsonDocument {
  std::string path;
  nlohmann::json root;
};

// Reads and parses `path`; syntax errors give "FILE:LINE:COLUMN: ...". Throws drumix::Error.
JsonDocument read_json_file(const std::string& path);

// Validates against a schema given as text (draft 7, as understood by valijson). Throws
// drumix::Error located at the most specific failing value. A document embedded in a larger file
// (a study's base job) gives its location as `pointer_prefix` ("/base_job").
void validate(const JsonDocument& document, const char* schema_text,
              const std::string& pointer_prefix = "");

// An input error at `pointer` (e.g. "/species/1/material") of the document.
[[noreturn]] void fail_at(const JsonDocument& document, const std::string& pointer,
                          const std::string& message);

// "/a/0/b" from the path pieces; escapes '~' and '/' as RFC 6901 says.
std::string json_pointer(std::initializer_list<std::string> pieces);

}  // namespace study
