#pragma once

#include <cstdint>

namespace store {

class SqliteConnection;

// The results database's schema: the SQL of each version's step (tables, views, the `about` and
// `units` rows), the identity a drumix file carries, and the one view rebuilt from the data
// (jobs_wide). store/results_database.h describes the tables and views for their users.

inline constexpr int kResultsSchemaVersion = 6;
inline constexpr std::int32_t kResultsApplicationId = 0x44524d58;  // "DRMX"

// Refuses, with a message saying why, a file another program made (another application_id, or
// none on a file with tables), one of a schema newer than this drumix knows and, for a reader,
// an empty file or one older than kResultsSchemaVersion (a read-write open must migrate it).
// `version` is the file's user_version.
void check_identity(SqliteConnection& connection, std::int64_t version, bool read_only);

// Takes the database from schema version `from` to kResultsSchemaVersion, one transaction per
// version, so a crash leaves it at the last completed version.
void migrate(SqliteConnection& connection, std::int64_t from);

// Recreates the jobs_wide view with one column per factor of every registered study, in the
// order studies were first registered. Inside the caller's transaction.
void rebuild_jobs_wide(SqliteConnection& connection);

}  // namespace store
