// Test support: a results database taken back to an older schema, as an older drumix would have
// left it, and SQL run through a plain SQLite connection, as another program would run it.
#pragma once

#include <sqlite3.h>

#include <string>

namespace store::testing {

// Runs `sql` on the file through its own connection; returns SQLite's error text ("" on success).
inline std::string raw_exec(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK) {
    sqlite3_close(db);
    return "cannot open " + path;
  }
  char* message = nullptr;
  const int code = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message);
  std::string text = code == SQLITE_OK ? "" : (message ? message : "error");
  sqlite3_free(message);
  sqlite3_close(db);
  return text;
}

// Undoes this drumix's migrations down to schema `version`; returns SQLite's error text.
inline std::string downgrade_database(const std::string& path, int version) {
  std::string sql;
  if (version < 6) {
    sql +=
        // Through a high offset: no row meets another's old key on the way.
        "UPDATE study_blocks SET block = block + 999999999; UPDATE study_blocks SET block = "
        "block - 1000000000; UPDATE block_factors SET block = block + 999999999; UPDATE "
        "block_factors SET block = block - 1000000000; UPDATE block_jobs SET block = block + "
        "999999999, replicate = replicate - 1; UPDATE block_jobs SET block = block - "
        "1000000000; UPDATE published_findings SET block = block - 1; DROP "
        "TABLE units; DELETE FROM about WHERE name = 'units'; DROP VIEW job_series; ALTER "
        "TABLE jobs DROP COLUMN sample_rows; CREATE VIEW job_series AS SELECT sj.study, "
        "sj.position, sj.label, sj.job, substr(sj.job, 1, 16) AS short_id, j.state, "
        "j.sample_times AS expected_times, (SELECT COUNT(DISTINCT s.t) FROM samples s WHERE "
        "s.job = j.id) AS recorded_times, (SELECT MAX(s.t) FROM samples s WHERE s.job = j.id) "
        "AS last_t, CASE WHEN j.sample_times IS NULL THEN NULL WHEN (SELECT COUNT(DISTINCT "
        "s.t) FROM samples s WHERE s.job = j.id) = j.sample_times THEN 1 ELSE 0 END AS complete "
        "FROM study_jobs sj JOIN jobs j ON j.id = sj.job;";
  }
  if (version < 5) {
    sql +=
        "DROP TABLE published_findings; DROP TABLE study_published; DELETE FROM about WHERE "
        "name IN ('published_findings', 'study_published');";
  }
  if (version < 4) {
    sql +=
        "DROP VIEW block_jobs_wide; DROP VIEW block_index_summary; DROP TABLE block_jobs; "
        "DROP TABLE block_factors; DROP TABLE study_blocks; DELETE FROM about WHERE name LIKE "
        "'block%' OR name = 'study_blocks';";
  }
  if (version < 3) {
    sql +=
        "DROP VIEW job_series; DELETE FROM about WHERE name = 'job_series'; ALTER TABLE jobs "
        "DROP COLUMN sample_times;";
  }
  if (version < 2) sql += "DROP VIEW job_fill; DELETE FROM about WHERE name = 'job_fill';";
  return raw_exec(path, sql + "PRAGMA user_version = " + std::to_string(version));
}

}  // namespace store::testing
