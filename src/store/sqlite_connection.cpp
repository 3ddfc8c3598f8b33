#include "store/sqlite_connection.h"

#include <sqlite3.h>

#include <cerrno>
#include <filesystem>
#include <set>

#include "core/safe_file.h"
#include "core/shortest_decimal.h"

namespace store {

namespace {

// Long enough for a report or `drumix query` reading a large study while the coordinator
// commits; short enough that a second writer learns quickly that one is running.
constexpr int kBusyTimeoutMs = 5000;

constexpr const char* kLockedMessage =
    "the database is locked by another writer (is another drumix run going?)";

// What a read-only connection may do beyond SQLite's own read-only refusal: ATTACH would open
// (or create) another file with a connection whose writes query_only alone guards, and a pragma
// with an argument could turn query_only off; both are denied. Pragmas that take a table name
// only describe the schema and stay allowed.
int read_only_authorizer(void*, int action, const char* first, const char* second, const char*,
                         const char*) {
  if (action == SQLITE_ATTACH || action == SQLITE_DETACH) return SQLITE_DENY;
  if (action != SQLITE_PRAGMA || second == nullptr) return SQLITE_OK;
  static const std::set<std::string, std::less<>> kDescriptive = {
      "table_info",       "table_xinfo",       "index_list",      "index_info", "index_xinfo",
      "foreign_key_list", "foreign_key_check", "integrity_check", "quick_check"};
  return kDescriptive.count(std::string_view(first)) != 0 ? SQLITE_OK : SQLITE_DENY;
}

// "file:PATH?immutable=1", PATH percent-encoded where a URI needs it.
std::string immutable_uri(const std::string& path) {
  std::string uri = "file:";
  for (const char c : path) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '%' || c == '?' || c == '#' || u < 0x21 || u >= 0x7f) {
      static const char* hex = "0123456789ABCDEF";
      uri += '%';
      uri += hex[u >> 4];
      uri += hex[u & 15];
    } else {
      uri += c;
    }
  }
  return uri + "?immutable=1";
}

}  // namespace

Statement::~Statement() {
  sqlite3_reset(statement_);
  sqlite3_clear_bindings(statement_);
}

Statement& Statement::bind(int index, std::string_view text) {
  check(sqlite3_bind_text(statement_, index, text.data(), static_cast<int>(text.size()),
                          SQLITE_TRANSIENT));
  return *this;
}

Statement& Statement::bind(int index, double value) {
  check(sqlite3_bind_double(statement_, index, value));
  return *this;
}

Statement& Statement::bind(int index, std::int64_t value) {
  check(sqlite3_bind_int64(statement_, index, value));
  return *this;
}

Statement& Statement::bind_null(int index) {
  check(sqlite3_bind_null(statement_, index));
  return *this;
}

bool Statement::step() {
  const int code = sqlite3_step(statement_);
  if (code == SQLITE_ROW) return true;
  if (code == SQLITE_DONE) return false;
  fail(code);
}

void Statement::run() {
  while (step()) {
  }
  sqlite3_reset(statement_);
}

bool Statement::is_null(int column) const {
  return sqlite3_column_type(statement_, column) == SQLITE_NULL;
}

std::string Statement::text(int column) const {
  const auto* bytes = sqlite3_column_text(statement_, column);
  return bytes == nullptr
             ? std::string()
             : std::string(reinterpret_cast<const char*>(bytes),
                           static_cast<std::size_t>(sqlite3_column_bytes(statement_, column)));
}

double Statement::real(int column) const { return sqlite3_column_double(statement_, column); }

std::int64_t Statement::integer(int column) const {
  return sqlite3_column_int64(statement_, column);
}

void Statement::check(int code) const {
  if (code != SQLITE_OK) fail(code);
}

void Statement::fail(int code) const {
  const char* sql = sqlite3_sql(statement_);
  std::string message = sqlite3_errmsg(db_);
  if ((code & 0xff) == SQLITE_BUSY) message = kLockedMessage;
  if ((code & 0xff) == SQLITE_FULL) {
    // Rolled back whole, like every failed write: free space and run again.
    throw drumix::Error("", drumix::write_failure(ENOSPC, path_), drumix::Error::Kind::kDiskFull);
  }
  throw drumix::Error(path_, message + " (in: " + std::string(sql ? sql : "?") + ")",
                      drumix::Error::Kind::kInternal);
}

void SqliteConnection::StatementFinalizer::operator()(sqlite3_stmt* statement) const {
  sqlite3_finalize(statement);
}

void SqliteConnection::ConnectionCloser::operator()(sqlite3* db) const { sqlite3_close(db); }

SqliteConnection::SqliteConnection(const std::string& path, Access access) : path_(path) {
  // A reader must leave no file behind. A WAL database that nobody has open has no -wal file,
  // and nothing of it lives outside the main file: it is read as immutable (no -shm, no -wal,
  // no locks), which also works on read-only media and in folders the reader cannot write.
  // While a -wal file exists (a study being written, or a writer killed before it could fold
  // the log in) its transactions are part of the database: the reader opens it the ordinary way.
  std::error_code error;
  const bool read_only = access == Access::kReadOnly;
  const bool immutable = read_only && !std::filesystem::exists(path + "-wal", error);
  const int flags = read_only ? SQLITE_OPEN_READONLY | (immutable ? SQLITE_OPEN_URI : 0)
                              : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  const std::string name = immutable ? immutable_uri(path) : path;
  sqlite3* db = nullptr;
  const int opened = sqlite3_open_v2(name.c_str(), &db, flags, nullptr);
  db_.reset(db);  // closed even when the open failed: SQLite hands back a handle for its message
  if (opened != SQLITE_OK) fail("cannot open the database", drumix::Error::Kind::kInput);
  if (!read_only && sqlite3_db_readonly(db, "main") == 1) {
    // SQLite quietly falls back to reading a file it may not write: say so now, not at the first
    // sample the study wants to record.
    throw drumix::Error(path,
                        "cannot write the database (a read-only file or filesystem); `status`, "
                        "`query` and `report` can read it where it is");
  }
  sqlite3_busy_timeout(db, kBusyTimeoutMs);
  // Defensive mode: no writable_schema and no other ways of corrupting the file from SQL.
  sqlite3_db_config(db, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
}

SqliteConnection::~SqliteConnection() = default;

void SqliteConnection::fail(const std::string& what, drumix::Error::Kind kind) const {
  throw drumix::Error(path_, what + ": " + (db_ ? sqlite3_errmsg(db_.get()) : "out of memory"),
                      kind);
}

Statement SqliteConnection::prepare(std::string_view sql) {
  auto it = cache_.find(sql);
  if (it == cache_.end()) {
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v3(db_.get(), sql.data(), static_cast<int>(sql.size()),
                           SQLITE_PREPARE_PERSISTENT, &statement, nullptr) != SQLITE_OK) {
      fail("cannot prepare \"" + std::string(sql) + "\"");
    }
    it = cache_.emplace(std::string(sql), StatementPtr(statement)).first;
  }
  return Statement(path_, db_.get(), it->second.get());
}

void SqliteConnection::exec(const std::string& sql, drumix::Error::Kind kind) {
  char* message = nullptr;
  const int code = sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, &message);
  if (code == SQLITE_OK) return;
  std::string text = message ? message : sqlite3_errstr(code);
  sqlite3_free(message);
  if ((code & 0xff) == SQLITE_BUSY) {
    text = kLockedMessage;
    kind = drumix::Error::Kind::kInput;
  }
  if ((code & 0xff) == SQLITE_FULL) {
    // A migration or pragma that found no room: rolled back whole; free space and run again.
    throw drumix::Error("", drumix::write_failure(ENOSPC, path_), drumix::Error::Kind::kDiskFull);
  }
  throw drumix::Error(path_, text, kind);
}

void SqliteConnection::exec_quietly(const std::string& sql) noexcept {
  sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, nullptr);
}

// The statement is reset before returning: a cursor left open would hold a read lock.
std::string SqliteConnection::pragma_text(const char* name) {
  Statement statement = prepare(std::string("PRAGMA ") + name);
  return statement.step() ? statement.text(0) : std::string();
}

std::int64_t SqliteConnection::pragma_integer(const char* name) {
  Statement statement = prepare(std::string("PRAGMA ") + name);
  return statement.step() ? statement.integer(0) : 0;
}

int SqliteConnection::changes() const { return sqlite3_changes(db_.get()); }

bool SqliteConnection::in_transaction() const { return sqlite3_get_autocommit(db_.get()) == 0; }

void SqliteConnection::refuse_writes() {
  exec("PRAGMA query_only = 1");
  sqlite3_set_authorizer(db_.get(), read_only_authorizer, nullptr);
}

// An error of a user's SQL statement (drumix query): their input, not a drumix bug.
void SqliteConnection::fail_query(int code) const {
  std::string message = std::string("SQL: ") + sqlite3_errmsg(db_.get());
  if ((code & 0xff) == SQLITE_AUTH) {
    message +=
        " (the database is open read-only: ATTACH, VACUUM INTO and pragma changes are refused)";
  }
  throw drumix::Error(path_, message, drumix::Error::Kind::kInput);
}

QueryResult SqliteConnection::query(const std::string& sql) {
  sqlite3_stmt* raw = nullptr;
  const char* tail = nullptr;
  const int prepared =
      sqlite3_prepare_v2(db_.get(), sql.c_str(), static_cast<int>(sql.size()), &raw, &tail);
  if (prepared != SQLITE_OK) fail_query(prepared);
  StatementPtr statement(raw);
  if (statement == nullptr) throw drumix::Error(path_, "no SQL statement given");
  for (const char* c = tail; c != nullptr && *c != '\0'; ++c) {
    if (*c != ';' && *c != ' ' && *c != '\n' && *c != '\t' && *c != '\r') {
      throw drumix::Error(path_, "one SQL statement at a time, please");
    }
  }
  QueryResult result;
  const int columns = sqlite3_column_count(raw);
  for (int c = 0; c < columns; ++c) result.columns.emplace_back(sqlite3_column_name(raw, c));
  while (true) {
    const int code = sqlite3_step(raw);
    if (code == SQLITE_DONE) break;
    if (code != SQLITE_ROW) fail_query(code);
    std::vector<QueryCell> row(static_cast<std::size_t>(columns));
    for (int c = 0; c < columns; ++c) {
      QueryCell& cell = row[static_cast<std::size_t>(c)];
      switch (sqlite3_column_type(raw, c)) {
        case SQLITE_INTEGER:
          cell.type = QueryCell::Type::kInteger;
          cell.text = std::to_string(sqlite3_column_int64(raw, c));
          break;
        case SQLITE_FLOAT:
          cell.type = QueryCell::Type::kReal;
          cell.text = drumix::shortest_decimal(sqlite3_column_double(raw, c));
          break;
        case SQLITE_TEXT:
          cell.type = QueryCell::Type::kText;
          cell.text.assign(reinterpret_cast<const char*>(sqlite3_column_text(raw, c)),
                           static_cast<std::size_t>(sqlite3_column_bytes(raw, c)));
          break;
        case SQLITE_BLOB: {
          cell.type = QueryCell::Type::kBlob;
          const auto* bytes = static_cast<const unsigned char*>(sqlite3_column_blob(raw, c));
          static constexpr char kHex[] = "0123456789abcdef";
          for (int i = 0; i < sqlite3_column_bytes(raw, c); ++i) {
            cell.text += kHex[bytes[i] >> 4];
            cell.text += kHex[bytes[i] & 0xf];
          }
          break;
        }
        default:
          break;
      }
    }
    result.rows.push_back(std::move(row));
  }
  return result;
}

}  // namespace store
