#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "store/query_result.h"

// SQLite's own handles, declared here so that only the store's sources include sqlite3.h.
struct sqlite3;
struct sqlite3_stmt;

namespace store {

// The store's one wrapper around SQLite's C interface: a connection to one database file, its
// cache of prepared statements and its nested transactions. It knows nothing of drumix's schema
// (store/results_schema.h) or records (store/results_database.h). Errors are drumix::Error whose
// `where` is the database file.

// SQL for the current UTC time as the database spells times: "2024-05-01T12:00:00.000Z".
inline constexpr const char* kSqlNow = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

// A cached statement in use: its bindings and cursor are reset when it goes out of scope, so the
// next user finds it clean whichever way this one left.
class Statement {
 public:
  Statement(const std::string& path, sqlite3* db, sqlite3_stmt* statement)
      : path_(path), db_(db), statement_(statement) {}
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int index, std::string_view text);
  Statement& bind(int index, const char* text) { return bind(index, std::string_view(text)); }
  Statement& bind(int index, const std::string& text) {
    return bind(index, std::string_view(text));
  }
  Statement& bind(int index, double value);
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  template <typename T>
  Statement& bind(int index, const std::optional<T>& value) {
    if (value) return bind(index, *value);
    return bind_null(index);
  }
  Statement& bind_null(int index);

  // Steps once: true when a row is ready.
  bool step();
  // Steps to the end and rewinds, keeping the bindings, so the statement can run again.
  void run();

  bool is_null(int column) const;
  std::string text(int column) const;
  double real(int column) const;
  std::int64_t integer(int column) const;
  std::optional<double> optional_real(int column) const {
    return is_null(column) ? std::nullopt : std::optional<double>(real(column));
  }
  std::optional<std::int64_t> optional_integer(int column) const {
    return is_null(column) ? std::nullopt : std::optional<std::int64_t>(integer(column));
  }
  std::optional<std::string> optional_text(int column) const {
    return is_null(column) ? std::nullopt : std::optional<std::string>(text(column));
  }

 private:
  void check(int code) const;
  [[noreturn]] void fail(int code) const;

  const std::string& path_;
  sqlite3* db_;
  sqlite3_stmt* statement_;
};

class SqliteConnection {
 public:
  enum class Access { kReadWrite, kReadOnly };

  // Opens `path`: read-write creates a missing file and refuses one SQLite could only read;
  // read-only needs the file and leaves nothing beside it. Sets a busy timeout and SQLite's
  // defensive mode (no writable_schema).
  SqliteConnection(const std::string& path, Access access);
  ~SqliteConnection();
  SqliteConnection(const SqliteConnection&) = delete;
  SqliteConnection& operator=(const SqliteConnection&) = delete;

  const std::string& path() const { return path_; }

  // A statement from the cache, prepared on first use.
  Statement prepare(std::string_view sql);
  // Runs a script of statements without results (migrations, pragmas, transaction control). A
  // locked database is a kInput error, a full disk kDiskFull, anything else `kind`.
  void exec(const std::string& sql, drumix::Error::Kind kind = drumix::Error::Kind::kInternal);
  // Runs `sql` and ignores any error: for rolling back where a destructor must not throw.
  void exec_quietly(const std::string& sql) noexcept;
  // The first column of the pragma's first row (empty or 0 without one).
  std::string pragma_text(const char* name);
  std::int64_t pragma_integer(const char* name);
  // Rows the last INSERT, UPDATE or DELETE changed.
  int changes() const;
  // Whether a transaction is open (SQLite is out of autocommit mode).
  bool in_transaction() const;

  // From now on the connection refuses every write (`PRAGMA query_only`), ATTACH and pragma
  // changes, so that a user's statement cannot modify any file.
  void refuse_writes();

  // Runs one statement of a user's SQL (`drumix query`); its errors are kInput.
  QueryResult query(const std::string& sql);

  // `what` with SQLite's last error message.
  [[noreturn]] void fail(const std::string& what,
                         drumix::Error::Kind kind = drumix::Error::Kind::kInternal) const;

 private:
  struct StatementFinalizer {
    void operator()(sqlite3_stmt* statement) const;
  };
  using StatementPtr = std::unique_ptr<sqlite3_stmt, StatementFinalizer>;

  [[noreturn]] void fail_query(int code) const;

  struct ConnectionCloser {
    void operator()(sqlite3* db) const;
  };

  std::string path_;
  // Declared before the cache, so destroyed after it: SQLite refuses to close a connection whose
  // statements are not finalised.
  std::unique_ptr<sqlite3, ConnectionCloser> db_;
  std::map<std::string, StatementPtr, std::less<>> cache_;
};

}  // namespace store
