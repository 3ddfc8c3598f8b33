#pragma once

#include <string>
#include <vector>

namespace store {

// One cell of a query result: SQLite's storage class and the value as text (integers in decimal,
// reals in their shortest round-trip spelling, blobs as hex).
struct QueryCell {
  enum class Type { kNull, kInteger, kReal, kText, kBlob };
  Type type = Type::kNull;
  std::string text;

  bool is_null() const { return type == Type::kNull; }
};

// The rows of one statement of a user's SQL (`drumix query`), with its column names.
struct QueryResult {
  std::vector<std::string> columns;
  std::vector<std::vector<QueryCell>> rows;
};

}  // namespace store
