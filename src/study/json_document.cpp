#include "study/json_document.h"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "core/error.h"
#include "core/printable.h"

namespace study {

namespace {

std::string escape(const std::string& piece) {
  std::string out;
  for (char c : piece) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

// valijson's context ["<root>", "[walls]", "[0]", "[plane]"] as "/walls/0/plane".
std::string pointer_of(const std::vector<std::string>& context) {
  std::string pointer;
  for (const auto& piece : context) {
    if (piece == "<root>") continue;
    std::string_view name = piece;
    if (name.size() >= 2 && name.front() == '[' && name.back() == ']') {
      name = name.substr(1, name.size() - 2);
    }
    if (name.size() >= 2 && name.front() == '"' && name.back() == '"') {
      name = name.substr(1, name.size() - 2);
    }
    pointer.push_back('/');
    pointer.append(escape(std::string(name)));
  }
  return pointer.empty() ? std::string("/") : pointer;
}

}  // namespace

std::string json_pointer(std::initializer_list<std::string> pieces) {
  std::string pointer;
  for (const auto& piece : pieces) {
    pointer.push_back('/');
    pointer.append(escape(piece));
  }
  return pointer.empty() ? std::string("/") : pointer;
}

void fail_at(const JsonDocument& document, const std::string& pointer, const std::string& message) {
  throw drumix::Error(document.path + ": " + pointer, message);
}

JsonDocument read_json_file(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw drumix::Error(path, "is a folder, not a JSON file: name the file inside it");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw drumix::Error(path, std::string("cannot open the file (") + std::strerror(errno) + ")");
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  // The parser stops at a NUL byte as at the end of the text: whatever follows (a binary tail, a
  // second document) would pass unread.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
    const std::size_t line = 1 + std::count(text.begin(), text.begin() + nul, '\n');
    const std::size_t line_start = text.rfind('\n', nul == 0 ? 0 : nul - 1);
    const std::size_t column = nul - (line_start == std::string::npos ? 0 : line_start + 1) + 1;
    throw drumix::Error(path + ":" + std::to_string(line) + ":" + std::to_string(column),
                        "invalid JSON: a NUL byte (the file is not text, or has binary data "
                        "after its JSON)");
  }
  JsonDocument document{path, {}};
  try {
    document.root = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Byte offset to line and column, for editors.
    const std::size_t at = std::min(e.byte == 0 ? 0 : e.byte - 1, text.size());
    const std::size_t line = 1 + std::count(text.begin(), text.begin() + at, '\n');
    const std::size_t line_start = text.rfind('\n', at == 0 ? 0 : at - 1);
    const std::size_t column = at - (line_start == std::string::npos ? 0 : line_start + 1) + 1;
    std::string what = e.what();
    const auto colon = what.find("syntax error");
    if (colon != std::string::npos) what = what.substr(colon);
    // nlohmann quotes everything it read of the bad token ("last read: '...'"): cut it short.
    what = drumix::printable(what, 300);
    throw drumix::Error(path + ":" + std::to_string(line) + ":" + std::to_string(column),
                        "invalid JSON: " + what);
  } catch (const nlohmann::json::exception& e) {
    // e.g. a number out of the range of a double (1e400)
    throw drumix::Error(path, std::string("invalid JSON: ") + e.what());
  }
  return document;
}

namespace {

// valijson reads every integer as a signed 64-bit one, so an unsigned value above INT64_MAX (a
// seed of 2^64 - 1) would be checked as a negative number. Such values are checked as INT64_MAX:
// every bound of the schemas lies below it.
nlohmann::json as_schema_sees_it(const nlohmann::json& value) {
  if (value.is_number_unsigned() &&
      value.get<std::uint64_t>() >
          static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    return std::numeric_limits<std::int64_t>::max();
  }
  if (value.is_structured()) {
    nlohmann::json copy = value;
    for (auto& item : copy) item = as_schema_sees_it(item);
    return copy;
  }
  return value;
}

}  // namespace

void validate(const JsonDocument& document, const char* schema_text,
              const std::string& pointer_prefix) {
  const nlohmann::json schema_json = nlohmann::json::parse(schema_text);
  valijson::Schema schema;
  valijson::SchemaParser parser;
  valijson::adapters::NlohmannJsonAdapter schema_adapter(schema_json);
  parser.populateSchema(schema_adapter, schema);
  valijson::Validator validator;
  valijson::ValidationResults results;
  const nlohmann::json checked = as_schema_sees_it(document.root);
  valijson::adapters::NlohmannJsonAdapter adapter(checked);
  if (validator.validate(schema, adapter, &results)) return;
  // The deepest error is the one that names the offending value; the others only say that an
  // enclosing object failed because of it.
  valijson::ValidationResults::Error error;
  valijson::ValidationResults::Error deepest;
  while (results.popError(error)) {
    if (error.context.size() > deepest.context.size()) deepest = error;
  }
  const std::string pointer = pointer_of(deepest.context);
  fail_at(document,
          pointer_prefix.empty() ? pointer : pointer_prefix + (pointer == "/" ? "" : pointer),
          deepest.description);
}

}  // namespace study
