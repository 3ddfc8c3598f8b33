#include "store/results_database.h"

#include <filesystem>

#include "core/error.h"
#include "core/printable.h"
#include "store/sqlite_connection.h"

namespace store {

namespace {

// quick_check reads every page and checks the b-trees' structure (not the indexes against their
// tables): O(size), a fraction of a second for a study's database.
void check_integrity(SqliteConnection& connection) {
  std::vector<std::string> problems;
  try {
    Statement check = connection.prepare("PRAGMA quick_check(3)");
    while (check.step()) {
      const std::string line = check.text(0);
      if (line != "ok") problems.push_back(line);
    }
  } catch (const drumix::Error& e) {
    problems.push_back(e.message());  // damage that stops the check itself (SQLITE_CORRUPT)
  }
  if (problems.empty()) return;
  std::string detail;
  for (const auto& p : problems) detail += (detail.empty() ? "" : "; ") + p;
  throw drumix::Error(
      connection.path(),
      "the database is damaged (SQLite's quick_check: " + drumix::printable(detail) +
          "). Nothing was written to it. Restore it from a backup, or move "
          "it away and run the study again: jobs whose checkpoints the new "
          "database cannot back restart from t = 0");
}

}  // namespace

ResultsDatabase::ResultsDatabase(const std::string& path, Mode mode) : mode_(mode) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw drumix::Error(path, "is a folder, not a results database");
  }
  if (mode == Mode::kReadOnly && !std::filesystem::exists(path, error)) {
    throw drumix::Error(path, "no such results database");
  }
  connection_ = std::make_unique<SqliteConnection>(
      path, mode == Mode::kReadOnly ? SqliteConnection::Access::kReadOnly
                                    : SqliteConnection::Access::kReadWrite);
  try {
    connection_->exec("PRAGMA foreign_keys = ON");
    std::int64_t version = 0;
    try {
      version = connection_->pragma_integer("user_version");
    } catch (const drumix::Error&) {
      std::error_code ignored;
      if (mode == Mode::kReadOnly && std::filesystem::exists(path + "-wal", ignored) &&
          !std::filesystem::exists(path + "-shm", ignored)) {
        // SQLite must create the -shm index to read a write-ahead log, and cannot here; reading
        // the main file alone would miss the transactions the log holds.
        throw drumix::Error(path,
                            "cannot be read here: its write-ahead log (" + path +
                                "-wal) has no -shm file beside it and the folder cannot be "
                                "written. Copy the database and its -wal file to a folder that "
                                "can be, or open it once where it was written (that folds the "
                                "log into the database)");
      }
      connection_->fail("not an SQLite database", drumix::Error::Kind::kInput);
    }
    check_identity(*connection_, version, mode == Mode::kReadOnly);
    version_at_open_ = version;
    check_integrity(*connection_);  // before anything is written into a damaged file
    if (mode == Mode::kReadOnly) {
      connection_->refuse_writes();
    } else {
      // WAL: readers (drumix status, query, report) never block the coordinator's writes, and a
      // killed writer leaves the last committed transaction intact. NORMAL sync is durable
      // against process crashes; only an OS crash may lose the last transactions, never
      // consistency.
      if (connection_->pragma_text("journal_mode = WAL") != "wal") {
        throw drumix::Error(path,
                            "cannot switch the database to WAL mode (a network file "
                            "system?)");
      }
      connection_->exec("PRAGMA synchronous = NORMAL");
      migrate(*connection_, version);
    }
  } catch (const drumix::Error& e) {
    if (e.kind() == drumix::Error::Kind::kInternal) {
      // The file could not be read as the schema expects: to the user, a bad input file.
      throw drumix::Error(e.where(), e.message(), drumix::Error::Kind::kInput);
    }
    throw;
  }
}

ResultsDatabase::~ResultsDatabase() = default;
ResultsDatabase::ResultsDatabase(ResultsDatabase&&) noexcept = default;
ResultsDatabase& ResultsDatabase::operator=(ResultsDatabase&&) noexcept = default;

const std::string& ResultsDatabase::path() const { return connection_->path(); }
ResultsDatabase::Mode ResultsDatabase::mode() const { return mode_; }
int ResultsDatabase::schema_version() const {
  return static_cast<int>(connection_->pragma_integer("user_version"));
}
int ResultsDatabase::schema_version_at_open() const { return static_cast<int>(version_at_open_); }
std::string ResultsDatabase::journal_mode() const {
  return connection_->pragma_text("journal_mode");
}

void ResultsDatabase::require_writable() const {
  if (mode_ != Mode::kReadWrite) {
    throw drumix::Error(path(), "the database is open read-only", drumix::Error::Kind::kInternal);
  }
}

ResultsDatabase::Transaction::Transaction(ResultsDatabase& database)
    : database_(&database), depth_(database.transaction_depth_) {
  database.require_writable();
  database.connection_->exec(depth_ == 0 ? std::string("BEGIN IMMEDIATE")
                                         : "SAVEPOINT drumix_" + std::to_string(depth_));
  ++database.transaction_depth_;
}

void ResultsDatabase::Transaction::commit() {
  if (done_) return;
  database_->connection_->exec(depth_ == 0 ? std::string("COMMIT")
                                           : "RELEASE drumix_" + std::to_string(depth_));
  done_ = true;
}

ResultsDatabase::Transaction::~Transaction() {
  --database_->transaction_depth_;
  if (done_) return;
  // Errors are ignored: a failed statement may already have ended the transaction, and a
  // destructor must not throw while an exception unwinds.
  SqliteConnection& connection = *database_->connection_;
  if (depth_ == 0) {
    if (connection.in_transaction()) connection.exec_quietly("ROLLBACK");
  } else {
    const std::string name = "drumix_" + std::to_string(depth_);
    connection.exec_quietly("ROLLBACK TO " + name + "; RELEASE " + name);
  }
}

QueryResult ResultsDatabase::query(const std::string& sql) { return connection_->query(sql); }

}  // namespace store
