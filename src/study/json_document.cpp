#include "study/json_document.h"

#include <algorithm>
#include <cctype>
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

// The schema node that describes the value at `pieces` of a document (its path below the root),
// following $ref into the definitions, oneOf branches and array items; null when none does.
const nlohmann::json* schema_at(const nlohmann::json& schema,
                                const std::vector<std::string>& pieces) {
  const auto follow = [&](const nlohmann::json* n) {
    while (n && n->contains("$ref")) {
      const std::string ref = (*n)["$ref"].get<std::string>();  // "#/definitions/drum"
      const auto& definitions = schema["definitions"];
      const std::string name = ref.substr(ref.rfind('/') + 1);
      n = definitions.contains(name) ? &definitions[name] : nullptr;
    }
    return n;
  };
  const nlohmann::json* node = follow(&schema);
  for (const auto& piece : pieces) {
    if (!node) return nullptr;
    const nlohmann::json* next = nullptr;
    const auto look = [&](const nlohmann::json* n) {
      n = follow(n);
      if (!n || next) return;
      if (n->contains("properties") && (*n)["properties"].contains(piece)) {
        next = follow(&(*n)["properties"][piece]);
      } else if (n->contains("items") && !piece.empty() &&
                 std::all_of(piece.begin(), piece.end(), ::isdigit)) {
        next = follow(&(*n)["items"]);
      }
    };
    look(node);
    if (node->contains("oneOf")) {
      for (const auto& branch : (*node)["oneOf"]) look(&branch);
    }
    node = next;
  }
  return node;
}

// The edit distance of two keys, for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// valijson's words, with what the schema allows there: the pattern a value must match, the keys
// an object may have (and the nearest to a misspelt one).
std::string explained(const std::string& description, const nlohmann::json* node) {
  if (!node) return description;
  if (description.find("'pattern'") != std::string::npos && node->contains("pattern")) {
    return "does not match the pattern " + (*node)["pattern"].get<std::string>() +
           (node->contains("description") ? " (" + (*node)["description"].get<std::string>() + ")"
                                          : std::string());
  }
  const std::string marker = "'additionalProperties' constraints: '";
  const std::size_t at = description.find(marker);
  if (at != std::string::npos && node->contains("properties")) {
    const std::size_t start = at + marker.size();
    const std::string key = description.substr(start, description.find('\'', start) - start);
    std::string keys;
    std::string nearest;
    std::size_t best = 3;  // at most two edits away, or a prefix of one
    for (const auto& [name, value] : (*node)["properties"].items()) {
      if (name == "$schema") continue;
      keys += (keys.empty() ? "" : ", ") + name;
      const std::size_t d = std::min(edit_distance(key, name),
                                     name.rfind(key, 0) == 0 ? std::size_t{2} : std::size_t{3});
      if (d < best) {
        best = d;
        nearest = name;
      }
    }
    return "unknown key '" + key + "'" +
           (nearest.empty() ? "" : "; did you mean '" + nearest + "'?") +
           " (the keys here: " + keys + ")";
  }
  return description;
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
  std::vector<std::string> pieces;
  for (std::size_t start = 1; pointer.size() > 1 && start <= pointer.size();) {
    const std::size_t end = std::min(pointer.find('/', start), pointer.size());
    pieces.push_back(pointer.substr(start, end - start));
    start = end + 1;
  }
  fail_at(document,
          pointer_prefix.empty() ? pointer : pointer_prefix + (pointer == "/" ? "" : pointer),
          explained(deepest.description, schema_at(schema_json, pieces)));
}

}  // namespace study
