#include "store/results_database.h"

#include <fmt/format.h>
#include <sqlite3.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "core/error.h"
#include "core/printable.h"
#include "core/safe_file.h"

namespace store {

namespace {

// Long enough for a report or `drumix query` reading a large study while the coordinator
// commits; short enough that a second writer learns quickly that one is running.
constexpr int kBusyTimeoutMs = 5000;

constexpr const char* kNow = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

// One step of the schema's history: the SQL that takes a database from version - 1 to version.
// A new schema version appends a step (ALTER TABLE, a new view, a data fix) and never edits an
// old one, so a database of any older version is brought up to date step by step.
struct Migration {
  int version;
  const char* sql;
};

constexpr Migration kMigrations[] = {
    {1, R"sql(
CREATE TABLE about (
  name TEXT PRIMARY KEY,
  kind TEXT NOT NULL CHECK (kind IN ('table', 'view')),
  description TEXT NOT NULL
) WITHOUT ROWID;

CREATE TABLE studies (
  name TEXT PRIMARY KEY CHECK (name <> ''),
  file TEXT NOT NULL,
  spec_json TEXT NOT NULL,
  created_at TEXT NOT NULL,
  updated_at TEXT NOT NULL
);

CREATE TABLE study_factors (
  study TEXT NOT NULL REFERENCES studies(name) ON DELETE CASCADE,
  factor TEXT NOT NULL CHECK (factor <> ''),
  position INTEGER NOT NULL,
  PRIMARY KEY (study, factor)
) WITHOUT ROWID;

CREATE TABLE jobs (
  id TEXT PRIMARY KEY CHECK (id <> ''),
  spec_json TEXT NOT NULL,
  state TEXT NOT NULL DEFAULT 'pending'
    CHECK (state IN ('pending', 'running', 'done', 'failed', 'interrupted')),
  attempts INTEGER NOT NULL DEFAULT 0 CHECK (attempts >= 0),
  worker TEXT,
  started_at TEXT,
  finished_at TEXT,
  error TEXT,
  particles INTEGER,
  steps INTEGER,
  time_step REAL,
  wall_seconds REAL,
  progress REAL NOT NULL DEFAULT 0 CHECK (progress >= 0 AND progress <= 1),
  estimated_core_hours REAL,
  created_at TEXT NOT NULL,
  updated_at TEXT NOT NULL
) WITHOUT ROWID;

CREATE TABLE study_jobs (
  study TEXT NOT NULL REFERENCES studies(name) ON DELETE CASCADE,
  job TEXT NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  label TEXT NOT NULL,
  position INTEGER NOT NULL,
  PRIMARY KEY (study, job)
) WITHOUT ROWID;
CREATE INDEX study_jobs_by_job ON study_jobs (job);

CREATE TABLE job_factors (
  job TEXT NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  factor TEXT NOT NULL CHECK (factor <> ''),
  value_text TEXT NOT NULL,
  value_num NUMERIC,
  PRIMARY KEY (job, factor)
) WITHOUT ROWID;

CREATE TABLE samples (
  job TEXT NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  t REAL NOT NULL,
  index_name TEXT NOT NULL CHECK (index_name <> ''),
  region TEXT NOT NULL,
  value REAL NOT NULL,
  PRIMARY KEY (job, t, index_name, region)
) WITHOUT ROWID;
CREATE INDEX samples_by_series ON samples (job, index_name, region, t);

CREATE TABLE job_events (
  seq INTEGER PRIMARY KEY,
  job TEXT NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  at TEXT NOT NULL,
  event TEXT NOT NULL CHECK (event <> ''),
  detail TEXT NOT NULL DEFAULT ''
);
CREATE INDEX job_events_by_job ON job_events (job, seq);

CREATE VIEW job_overview AS
SELECT sj.study, sj.position, sj.job, substr(sj.job, 1, 16) AS short_id, sj.label, j.state,
       j.attempts, j.progress, j.worker, j.started_at, j.finished_at, j.wall_seconds, j.particles,
       j.steps, j.time_step, j.estimated_core_hours, j.error,
       (SELECT COUNT(*) FROM samples s WHERE s.job = j.id) AS samples
FROM study_jobs sj JOIN jobs j ON j.id = sj.job;

CREATE VIEW job_factor_table AS
SELECT sj.study, sj.job, substr(sj.job, 1, 16) AS short_id, sj.label, j.state, sf.position,
       f.factor, f.value_text, f.value_num
FROM study_jobs sj
JOIN jobs j ON j.id = sj.job
JOIN study_factors sf ON sf.study = sj.study
JOIN job_factors f ON f.job = sj.job AND f.factor = sf.factor;

CREATE VIEW jobs_wide AS
SELECT sj.study, sj.position, sj.job, substr(sj.job, 1, 16) AS short_id, sj.label, j.state
FROM study_jobs sj JOIN jobs j ON j.id = sj.job;

CREATE VIEW index_summary AS
WITH series AS (
  SELECT job, index_name, region, t, value,
         LAST_VALUE(value) OVER (PARTITION BY job, index_name, region ORDER BY t
                                 ROWS BETWEEN UNBOUNDED PRECEDING AND UNBOUNDED FOLLOWING)
           AS final_value
  FROM samples)
SELECT job, index_name, region, COUNT(*) AS samples, MIN(t) AS t_first, MAX(t) AS t_last,
       AVG(value) AS mean_value, MAX(final_value) AS final_value, MAX(value) AS max_value,
       MIN(value) AS min_value, MIN(CASE WHEN value >= 0.9 * final_value THEN t END) AS t90
FROM series
GROUP BY job, index_name, region;

CREATE VIEW study_index_summary AS
SELECT sj.study, sj.position, sj.label, s.*
FROM study_jobs sj JOIN index_summary s ON s.job = sj.job;

INSERT INTO about (name, kind, description) VALUES
  ('about', 'table', 'This table: what each table and view of a drumix results database holds.'),
  ('studies', 'table', 'One row per study registered here: name, study file, its JSON, times.'),
  ('study_factors', 'table',
   'The factor names (job-spec paths such as rotation.rpm) of each study, in design order.'),
  ('jobs', 'table',
   'One row per distinct job; id = SHA-256 of the resolved job spec and model version. State ' ||
   '(pending, running, done, failed, interrupted), attempts, worker, UTC times, last error, ' ||
   'bead count, steps, time step [s], wall time [s], progress (0-1), estimated core-hours.'),
  ('study_jobs', 'table',
   'Which jobs make up each study, with the case label the study gives the job. A job shared ' ||
   'by two studies is stored once in jobs.'),
  ('job_factors', 'table',
   'Factor values of each job, long form: value_text as written, value_num when numeric.'),
  ('samples', 'table',
   'Mixing index samples, long form: job, simulated time t [s], index_name, region, value.'),
  ('job_events', 'table', 'Log of each job: starts, completions, failures, interruptions, ' ||
   'sample replacements on resume, retries.'),
  ('job_overview', 'view', 'Jobs of each study with label, state, attempts, progress, times, ' ||
   'error and number of samples.'),
  ('job_factor_table', 'view', 'Factor values of each study''s jobs in long form, with label ' ||
   'and state.'),
  ('jobs_wide', 'view', 'Jobs of each study with one column per factor (the union of the ' ||
   'factors of all studies; quote dotted names: SELECT "rotation.rpm" FROM jobs_wide).'),
  ('index_summary', 'view', 'Per job, index and region: number of samples, first and last t, ' ||
   'mean over the samples, final value (at the last t), maximum, minimum, and t90: the first t ' ||
   'at which the value reached 90 % of the final value.'),
  ('study_index_summary', 'view', 'index_summary with the study and case label of each job.');
)sql"},
    {2, R"sql(
CREATE VIEW job_fill AS
SELECT sj.study, sj.position, sj.label, sj.job, substr(sj.job, 1, 16) AS short_id,
       MAX(CASE WHEN s.index_name = 'fill_fraction' THEN s.value END) AS fill_fraction,
       MAX(CASE WHEN s.index_name = 'fill_solid_fraction' THEN s.value END) AS solid_fraction,
       MAX(CASE WHEN s.index_name = 'fill_surface_height' THEN s.value END) AS surface_height,
       MAX(CASE WHEN s.index_name = 'fill_bulk_packing' THEN s.value END) AS bulk_packing
FROM study_jobs sj
JOIN samples s ON s.job = sj.job AND s.t = 0 AND s.region = 'all'
  AND s.index_name IN ('fill_fraction', 'fill_solid_fraction', 'fill_surface_height',
                       'fill_bulk_packing')
GROUP BY sj.study, sj.job;

INSERT INTO about (name, kind, description) VALUES
  ('job_fill', 'view', 'The fill each job''s bed got, measured when rotation starts: ' ||
   'fill_fraction (bulk volume below the free surface over the drum''s free volume), ' ||
   'solid_fraction (of the bed''s interior), surface_height [m] (the axis at 0) and ' ||
   'bulk_packing (solid over bulk volume).');
)sql"},
    {3, R"sql(
ALTER TABLE jobs ADD COLUMN sample_times INTEGER CHECK (sample_times IS NULL OR sample_times > 0);

CREATE VIEW job_series AS
SELECT sj.study, sj.position, sj.label, sj.job, substr(sj.job, 1, 16) AS short_id, j.state,
       j.sample_times AS expected_times,
       (SELECT COUNT(DISTINCT s.t) FROM samples s WHERE s.job = j.id) AS recorded_times,
       (SELECT MAX(s.t) FROM samples s WHERE s.job = j.id) AS last_t,
       CASE WHEN j.sample_times IS NULL THEN NULL
            WHEN (SELECT COUNT(DISTINCT s.t) FROM samples s WHERE s.job = j.id) = j.sample_times
            THEN 1 ELSE 0 END AS complete
FROM study_jobs sj JOIN jobs j ON j.id = sj.job;

INSERT INTO about (name, kind, description) VALUES
  ('job_series', 'view', 'Whether each job''s index series is whole: expected_times (sample ' ||
   'times its spec asks for; NULL for jobs registered by a drumix before schema 3), ' ||
   'recorded_times (distinct t in samples), last_t [s] and complete (1, 0, or NULL when not ' ||
   'known). A done job with complete = 0 lost samples: drumix run reruns it.');
UPDATE about SET description = description || ' sample_times: the number of sample times ' ||
   'its spec asks for.' WHERE name = 'jobs';
)sql"},
    {4, R"sql(
CREATE TABLE study_blocks (
  study TEXT NOT NULL REFERENCES studies(name) ON DELETE CASCADE,
  block INTEGER NOT NULL CHECK (block >= 0),
  label TEXT NOT NULL,
  kind TEXT NOT NULL CHECK (kind IN ('factorial', 'cases')),
  PRIMARY KEY (study, block)
) WITHOUT ROWID;

CREATE TABLE block_factors (
  study TEXT NOT NULL,
  block INTEGER NOT NULL,
  factor TEXT NOT NULL CHECK (factor <> ''),
  factor_position INTEGER NOT NULL,
  level_position INTEGER NOT NULL,
  level_text TEXT NOT NULL,
  level_num NUMERIC,
  PRIMARY KEY (study, block, factor, level_position),
  FOREIGN KEY (study, block) REFERENCES study_blocks (study, block) ON DELETE CASCADE
) WITHOUT ROWID;

CREATE TABLE block_jobs (
  study TEXT NOT NULL,
  block INTEGER NOT NULL,
  job TEXT NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  label TEXT NOT NULL,
  case_label TEXT NOT NULL,
  replicate INTEGER NOT NULL CHECK (replicate >= 0),
  position INTEGER NOT NULL,
  PRIMARY KEY (study, block, job),
  FOREIGN KEY (study, block) REFERENCES study_blocks (study, block) ON DELETE CASCADE
) WITHOUT ROWID;
CREATE INDEX block_jobs_by_job ON block_jobs (job);

CREATE VIEW block_index_summary AS
SELECT bj.study, bj.block, b.label AS block_label, b.kind, bj.position, bj.label, bj.case_label,
       bj.replicate, bj.job, substr(bj.job, 1, 16) AS short_id, s.index_name, s.region, s.samples, s.mean_value,
       s.final_value, s.max_value, s.t90
FROM block_jobs bj JOIN study_blocks b ON b.study = bj.study AND b.block = bj.block
LEFT JOIN index_summary s ON s.job = bj.job;

-- jobs_wide's columns change with the registered factors; * picks them up at every use.
CREATE VIEW block_jobs_wide AS
SELECT b.label AS block_label, bj.block, bj.position AS case_position, bj.case_label,
       bj.replicate, w.*
FROM block_jobs bj JOIN study_blocks b ON b.study = bj.study AND b.block = bj.block
JOIN jobs_wide w ON w.study = bj.study AND w.job = bj.job;

INSERT INTO about (name, kind, description) VALUES
  ('study_blocks', 'table', 'The blocks of each study''s design, in design order (block from ' ||
   '0): label, kind (factorial or cases).'),
  ('block_factors', 'table', 'The factors of each block and the levels each takes in it, in ' ||
   'order (level_text; level_num when numeric).'),
  ('block_jobs', 'table', 'Which jobs make up each block: label (with the replicate), ' ||
   'case_label (without), replicate (0 first) and position; a job may belong to several blocks.'),
  ('block_index_summary', 'view', 'Per block and case: the index summaries (mean, final, ' ||
   'max, t90) of its job, for each index and region.'),
  ('block_jobs_wide', 'view', 'Per block and case: the job with one column per factor (as ' ||
   'jobs_wide), for tables by block.');
)sql"},
    {5, R"sql(
CREATE TABLE study_published (
  study TEXT PRIMARY KEY REFERENCES studies(name) ON DELETE CASCADE,
  source TEXT NOT NULL,
  note TEXT NOT NULL,
  scope TEXT NOT NULL CHECK (scope IN ('numbers', 'signs_and_rankings'))
) WITHOUT ROWID;

-- A finding names its block by number (and keeps the label for people): registering the blocks
-- again deletes the study's findings with them, and register_published writes them anew.
CREATE TABLE published_findings (
  study TEXT NOT NULL REFERENCES study_published(study) ON DELETE CASCADE,
  position INTEGER NOT NULL CHECK (position >= 0),
  block INTEGER NOT NULL,
  block_label TEXT NOT NULL,
  factor TEXT NOT NULL CHECK (factor <> ''),
  kind TEXT NOT NULL CHECK (kind IN ('percent_change', 'optimum', 'spread_bound')),
  index_name TEXT NOT NULL CHECK (index_name <> ''),
  level_text TEXT,
  reference_text TEXT,
  given_json TEXT NOT NULL,
  value REAL,
  quote TEXT NOT NULL,
  where_text TEXT NOT NULL,
  PRIMARY KEY (study, position),
  FOREIGN KEY (study, block) REFERENCES study_blocks (study, block) ON DELETE CASCADE
) WITHOUT ROWID;

INSERT INTO about (name, kind, description) VALUES
  ('study_published', 'table', 'Per study, the published source its file names (source, ' ||
   'note) and what of its numbers is comparable (scope: numbers, or signs_and_rankings for a ' ||
   'scaled study).'),
  ('published_findings', 'table', 'The source''s findings, in order: the block (number and ' ||
   'label), factor, kind (percent_change, optimum, spread_bound), index_name, level_text and ' ||
   'reference_text (as block_factors.level_text), given_json (the other factors'' levels), ' ||
   'value (% change, or the spread bound in %), quote and where_text.');
)sql"},
    {6, R"sql(
-- Blocks and replicates count from 1, as the case labels ("case 1, replicate 2") and the report's
-- block_<N>_* files do. Keys move through a high offset so that no row meets another's old key on
-- the way (SQLite checks uniqueness row by row), and the foreign keys between the block tables are
-- checked at commit.
PRAGMA defer_foreign_keys = ON;
UPDATE study_blocks SET block = block + 1000000001;
UPDATE study_blocks SET block = block - 1000000000;
UPDATE block_factors SET block = block + 1000000001;
UPDATE block_factors SET block = block - 1000000000;
UPDATE block_jobs SET block = block + 1000000001, replicate = replicate + 1;
UPDATE block_jobs SET block = block - 1000000000;
UPDATE published_findings SET block = block + 1;

-- The sample rows a job held when it was done: losing any (one index of one region at one time,
-- or a whole series) afterwards shows in job_series. Jobs done before this version count what
-- they hold now.
ALTER TABLE jobs ADD COLUMN sample_rows INTEGER CHECK (sample_rows IS NULL OR sample_rows >= 0);
UPDATE jobs SET sample_rows = (SELECT COUNT(*) FROM samples s WHERE s.job = jobs.id)
WHERE state = 'done';

DROP VIEW job_series;
CREATE VIEW job_series AS
SELECT sj.study, sj.position, sj.label, sj.job, substr(sj.job, 1, 16) AS short_id, j.state,
       j.sample_times AS expected_times,
       (SELECT COUNT(DISTINCT s.t) FROM samples s WHERE s.job = j.id) AS recorded_times,
       (SELECT MAX(s.t) FROM samples s WHERE s.job = j.id) AS last_t,
       j.sample_rows AS expected_rows,
       (SELECT COUNT(*) FROM samples s WHERE s.job = j.id) AS recorded_rows,
       CASE WHEN j.sample_times IS NULL THEN NULL
            WHEN (SELECT COUNT(DISTINCT s.t) FROM samples s WHERE s.job = j.id) <> j.sample_times
            THEN 0
            WHEN j.sample_rows IS NOT NULL
                 AND (SELECT COUNT(*) FROM samples s WHERE s.job = j.id) <> j.sample_rows
            THEN 0 ELSE 1 END AS complete
FROM study_jobs sj JOIN jobs j ON j.id = sj.job;

CREATE TABLE units (
  name TEXT PRIMARY KEY CHECK (name <> ''),
  unit TEXT NOT NULL CHECK (unit <> ''),
  description TEXT NOT NULL
) WITHOUT ROWID;

INSERT INTO units (name, unit, description) VALUES
  ('samples.t', 's', 'rotation time: seconds since the drum started turning (0 = end of settling)'),
  ('samples.value', 'by index', 'the unit of the index_name: see the rows index:<name>'),
  ('index:nn', '1', 'nearest-neighbour mixing index: 0 segregated, about 1 mixed'),
  ('index:nn_normalised', '1', 'the nearest-neighbour index over its value for a random mixture'),
  ('index:lacey_*', '1', 'Lacey index on the named grid: 0 segregated, 1 random mixture'),
  ('index:kinetic_energy', 'J', 'translational + rotational kinetic energy of the beads'),
  ('index:repose_angle', 'deg', 'dynamic angle of repose'),
  ('index:repose_angle_robust', 'deg', 'dynamic angle of repose, outlier-resistant fit'),
  ('index:corotation', '1', 'share of near-wall beads moving with the wall'),
  ('index:corotation_angular', '1', 'share of near-wall beads turning with the wall'),
  ('index:froude', '1', 'Froude number omega^2 R / g'),
  ('index:flow_regime', 'code', '0 slipping, 1 slumping, 2 rolling, 3 cascading, ' ||
   '4 cataracting, 5 centrifuging'),
  ('index:fill_fraction', '1', 'bulk volume below the free surface over the drum''s free volume'),
  ('index:fill_solid_fraction', '1', 'solid fraction of the bed''s interior'),
  ('index:fill_surface_height', 'm', 'height of the free surface above the axis'),
  ('index:fill_bulk_packing', '1', 'solid fraction of the bulk'),
  ('index:fill_max_overlap', '1', 'deepest bead-bead overlap at the start of rotation, over ' ||
   'the smaller bead''s radius'),
  ('jobs.time_step', 's', 'engine time step'),
  ('jobs.wall_seconds', 's', 'wall-clock time of the job''s last run'),
  ('jobs.estimated_core_hours', 'h', 'core-hours drumix plan estimated'),
  ('jobs.progress', '1', 'share of the job done, 0 to 1'),
  ('jobs.particles', 'count', 'beads in the bed'),
  ('jobs.steps', 'count', 'engine steps of the whole job (fill, settle, rotation)'),
  ('index_summary.t_first', 's', 'rotation time of the series'' first sample'),
  ('index_summary.t_last', 's', 'rotation time of its last sample'),
  ('index_summary.t90', 's', 'first rotation time the index reaches 90 % of its final value'),
  ('index_summary.mean_value', 'by index', 'in the unit of its index_name'),
  ('index_summary.final_value', 'by index', 'in the unit of its index_name'),
  ('index_summary.max_value', 'by index', 'in the unit of its index_name'),
  ('index_summary.min_value', 'by index', 'in the unit of its index_name'),
  ('job_fill.surface_height', 'm', 'as index:fill_surface_height'),
  ('job_series.last_t', 's', 'rotation time of the last sample held');

UPDATE about SET description = 'The blocks of each study''s design, in design order (block ' ||
  'from 1, as the report''s block_<N>_* files): label, kind (factorial or cases).'
  WHERE name = 'study_blocks';
UPDATE about SET description = 'Which jobs make up each block: label (with the replicate), ' ||
  'case_label (without), replicate (from 1, as in the labels) and position (a sort key); a job ' ||
  'may belong to several blocks.' WHERE name = 'block_jobs';
UPDATE about SET description = description || ' expected_rows (sample rows the job held when ' ||
  'done) and recorded_rows (held now): a job that lost any sample is not complete.'
  WHERE name = 'job_series';
UPDATE about SET description = description || ' sample_rows: the sample rows it held when done.'
  WHERE name = 'jobs';
INSERT INTO about (name, kind, description) VALUES
  ('units', 'table', 'The unit of every dimensioned column and of each index''s values ' ||
   '(name: table.column, or index:<index_name>; unit 1 is dimensionless). Numbers elsewhere ' ||
   'are SI: lengths in m, times in s.');
)sql"},
};

// Blocks and replicates are stored from 1 (schema 6), as the case labels and the report's
// block_<N>_* files count them; the records count them from 0.
constexpr std::int64_t kStoredNumberBase = 1;

constexpr int kLatestVersion = kMigrations[std::size(kMigrations) - 1].version;
static_assert(kLatestVersion == kResultsSchemaVersion,
              "a schema version needs its migration step, and the last step is the current one");

struct StatementFinalizer {
  void operator()(sqlite3_stmt* statement) const { sqlite3_finalize(statement); }
};
using StatementPtr = std::unique_ptr<sqlite3_stmt, StatementFinalizer>;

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

std::string format_real(double value) {
  std::array<char, 64> buffer{};
  const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return error == std::errc() ? std::string(buffer.data(), end) : std::to_string(value);
}

std::string quote_identifier(const std::string& name) {
  std::string out = "\"";
  for (char c : name) {
    out += c;
    if (c == '"') out += '"';
  }
  return out + "\"";
}

std::string quote_literal(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

}  // namespace

std::string_view to_string(JobState state) {
  switch (state) {
    case JobState::kPending:
      return "pending";
    case JobState::kRunning:
      return "running";
    case JobState::kDone:
      return "done";
    case JobState::kFailed:
      return "failed";
    case JobState::kInterrupted:
      return "interrupted";
  }
  return "pending";
}

JobState job_state_from_string(std::string_view text) {
  for (JobState state : {JobState::kPending, JobState::kRunning, JobState::kDone, JobState::kFailed,
                         JobState::kInterrupted}) {
    if (to_string(state) == text) return state;
  }
  throw drumix::Error("results database", "unknown job state \"" + std::string(text) + "\"",
                      drumix::Error::Kind::kInternal);
}

// A cached statement in use: its bindings and cursor are reset when it goes out of scope, so the
// next user finds it clean whichever way this one left.
class Statement {
 public:
  Statement(const std::string& path, sqlite3* db, sqlite3_stmt* statement)
      : path_(path), db_(db), statement_(statement) {}
  ~Statement() {
    sqlite3_reset(statement_);
    sqlite3_clear_bindings(statement_);
  }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int index, std::string_view text) {
    check(sqlite3_bind_text(statement_, index, text.data(), static_cast<int>(text.size()),
                            SQLITE_TRANSIENT));
    return *this;
  }
  Statement& bind(int index, const char* text) { return bind(index, std::string_view(text)); }
  Statement& bind(int index, const std::string& text) {
    return bind(index, std::string_view(text));
  }
  Statement& bind(int index, double value) {
    check(sqlite3_bind_double(statement_, index, value));
    return *this;
  }
  Statement& bind(int index, std::int64_t value) {
    check(sqlite3_bind_int64(statement_, index, value));
    return *this;
  }
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  template <typename T>
  Statement& bind(int index, const std::optional<T>& value) {
    if (value) return bind(index, *value);
    check(sqlite3_bind_null(statement_, index));
    return *this;
  }

  // Steps once: true when a row is ready.
  bool step() {
    const int code = sqlite3_step(statement_);
    if (code == SQLITE_ROW) return true;
    if (code == SQLITE_DONE) return false;
    fail(code);
  }
  // Steps to the end and rewinds, keeping the bindings, so the statement can run again.
  void run() {
    while (step()) {
    }
    sqlite3_reset(statement_);
  }

  bool is_null(int column) const { return sqlite3_column_type(statement_, column) == SQLITE_NULL; }
  std::string text(int column) const {
    const auto* bytes = sqlite3_column_text(statement_, column);
    return bytes == nullptr
               ? std::string()
               : std::string(reinterpret_cast<const char*>(bytes),
                             static_cast<std::size_t>(sqlite3_column_bytes(statement_, column)));
  }
  double real(int column) const { return sqlite3_column_double(statement_, column); }
  std::int64_t integer(int column) const { return sqlite3_column_int64(statement_, column); }
  std::optional<double> optional_real(int column) const {
    return is_null(column) ? std::nullopt : std::optional<double>(real(column));
  }
  std::optional<std::int64_t> optional_integer(int column) const {
    return is_null(column) ? std::nullopt : std::optional<std::int64_t>(integer(column));
  }

 private:
  void check(int code) const {
    if (code != SQLITE_OK) fail(code);
  }
  [[noreturn]] void fail(int code) const {
    const char* sql = sqlite3_sql(statement_);
    std::string message = sqlite3_errmsg(db_);
    if ((code & 0xff) == SQLITE_BUSY) {
      message = "the database is locked by another writer (is another drumix run going?)";
    }
    if ((code & 0xff) == SQLITE_FULL) {
      // Rolled back whole, like every failed write: free space and run again.
      throw drumix::Error("", drumix::write_failure(ENOSPC, path_), drumix::Error::Kind::kDiskFull);
    }
    throw drumix::Error(path_, message + " (in: " + std::string(sql ? sql : "?") + ")",
                        drumix::Error::Kind::kInternal);
  }

  const std::string& path_;
  sqlite3* db_;
  sqlite3_stmt* statement_;
};

struct ResultsDatabase::Impl {
  std::string path;
  std::int64_t version_at_open = 0;  // before any migration
  Mode mode = Mode::kReadWrite;
  sqlite3* db = nullptr;
  int depth = 0;  // open Transaction guards
  std::map<std::string, StatementPtr, std::less<>> cache;

  ~Impl() {
    // Statements first: sqlite3_close refuses a connection with unfinalised statements.
    cache.clear();
    if (db != nullptr) sqlite3_close(db);
  }

  [[noreturn]] void fail(const std::string& what,
                         drumix::Error::Kind kind = drumix::Error::Kind::kInternal) const {
    throw drumix::Error(path, what + ": " + (db ? sqlite3_errmsg(db) : "out of memory"), kind);
  }

  Statement prepare(std::string_view sql) {
    auto it = cache.find(sql);
    if (it == cache.end()) {
      sqlite3_stmt* statement = nullptr;
      if (sqlite3_prepare_v3(db, sql.data(), static_cast<int>(sql.size()),
                             SQLITE_PREPARE_PERSISTENT, &statement, nullptr) != SQLITE_OK) {
        fail("cannot prepare \"" + std::string(sql) + "\"");
      }
      it = cache.emplace(std::string(sql), StatementPtr(statement)).first;
    }
    return Statement(path, db, it->second.get());
  }

  // An error of a user's SQL statement (drumix query): their input, not a drumix bug.
  [[noreturn]] void fail_query(int code) const {
    std::string message = std::string("SQL: ") + sqlite3_errmsg(db);
    if ((code & 0xff) == SQLITE_AUTH) {
      message +=
          " (the database is open read-only: ATTACH, VACUUM INTO and pragma changes are refused)";
    }
    throw drumix::Error(path, message, drumix::Error::Kind::kInput);
  }

  // Runs a script of statements without results (migrations, pragmas, transaction control).
  void exec(const std::string& sql, drumix::Error::Kind kind = drumix::Error::Kind::kInternal) {
    char* message = nullptr;
    const int code = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message);
    if (code != SQLITE_OK) {
      std::string text = message ? message : sqlite3_errstr(code);
      sqlite3_free(message);
      if ((code & 0xff) == SQLITE_BUSY) {
        text = "the database is locked by another writer (is another drumix run going?)";
        kind = drumix::Error::Kind::kInput;
      }
      if ((code & 0xff) == SQLITE_FULL) {
        // A migration or pragma that found no room: rolled back whole; free space and run again.
        throw drumix::Error("", drumix::write_failure(ENOSPC, path),
                            drumix::Error::Kind::kDiskFull);
      }
      throw drumix::Error(path, text, kind);
    }
  }

  // The statement is reset before returning: a cursor left open would hold a read lock.
  std::string pragma_text(const char* name) {
    Statement statement = prepare(std::string("PRAGMA ") + name);
    return statement.step() ? statement.text(0) : std::string();
  }

  std::int64_t pragma_integer(const char* name) {
    Statement statement = prepare(std::string("PRAGMA ") + name);
    return statement.step() ? statement.integer(0) : 0;
  }

  void require_writable() const {
    if (mode != Mode::kReadWrite) {
      throw drumix::Error(path, "the database is open read-only", drumix::Error::Kind::kInternal);
    }
  }

  void check_identity(std::int64_t version);
  void check_integrity();
  void migrate(std::int64_t from);
  void rebuild_jobs_wide();
  JobState state_of(const std::string& id);
  void set_state_from_running(const std::string& id, JobState state, const std::string& event,
                              const std::string& detail);
  void insert_samples(const std::string& id, const std::vector<Sample>& samples);
  void log(const std::string& id, const std::string& event, const std::string& detail);
};

void ResultsDatabase::Impl::check_identity(std::int64_t version) {
  const std::int64_t application = pragma_integer("application_id");
  if (application != 0 && application != kResultsApplicationId) {
    throw drumix::Error(path, "not a drumix results database (another program's SQLite file)");
  }
  if (application == 0) {
    Statement count = prepare("SELECT COUNT(*) FROM sqlite_schema");
    const bool empty = count.step() && count.integer(0) == 0;
    if (!empty || version != 0) {
      throw drumix::Error(path, "not a drumix results database (an SQLite file with other tables)");
    }
    if (mode == Mode::kReadOnly) {
      throw drumix::Error(path, "not a drumix results database (an empty SQLite file)");
    }
  }
  if (version > kResultsSchemaVersion) {
    throw drumix::Error(path, "written by a newer drumix (schema version " +
                                  std::to_string(version) + "; this drumix knows up to " +
                                  std::to_string(kResultsSchemaVersion) + ")");
  }
  if (mode == Mode::kReadOnly && version < kResultsSchemaVersion) {
    throw drumix::Error(
        path, "written by an older drumix (schema version " + std::to_string(version) +
                  ", or its creation or upgrade was cut short, by a full disk "
                  "say): `drumix upgrade --db " +
                  path + "` brings it to version " + std::to_string(kResultsSchemaVersion) +
                  " without running anything, as does `drumix run` on its study "
                  "(finished jobs are kept either way)");
  }
}

void ResultsDatabase::Impl::check_integrity() {
  // quick_check reads every page and checks the b-trees' structure (not the indexes against
  // their tables): O(size), a fraction of a second for a study's database.
  std::vector<std::string> problems;
  try {
    Statement check = prepare("PRAGMA quick_check(3)");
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
      path, "the database is damaged (SQLite's quick_check: " + drumix::printable(detail) +
                "). Nothing was written to it. Restore it from a backup, or move "
                "it away and run the study again: jobs whose checkpoints the new "
                "database cannot back restart from t = 0");
}

void ResultsDatabase::Impl::migrate(std::int64_t from) {
  for (const Migration& step : kMigrations) {
    if (step.version <= from) continue;
    // One transaction per step: a crash leaves the database at the last completed version.
    exec("BEGIN IMMEDIATE");
    try {
      exec(step.sql);
      exec("PRAGMA user_version = " + std::to_string(step.version));
      exec("PRAGMA application_id = " + std::to_string(kResultsApplicationId));
      exec("COMMIT");
    } catch (...) {
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }
}

void ResultsDatabase::Impl::rebuild_jobs_wide() {
  // Columns in the order studies were first registered (studies keeps its rowid for this: an
  // upsert leaves it unchanged), each study's factors in design order.
  std::vector<std::string> factors;
  {
    Statement statement = prepare(
        "SELECT sf.factor FROM study_factors sf JOIN studies s ON s.name = sf.study "
        "ORDER BY s.rowid, sf.position");
    while (statement.step()) {
      std::string factor = statement.text(0);
      if (std::find(factors.begin(), factors.end(), factor) == factors.end()) {
        factors.push_back(std::move(factor));
      }
    }
  }
  // Fixed columns first; a factor that happens to share one's name gets a "factor:" prefix.
  static const std::set<std::string> kFixed = {"study",    "position", "job",
                                               "short_id", "label",    "state"};
  std::string sql =
      "CREATE VIEW jobs_wide AS\nSELECT sj.study, sj.position, sj.job, substr(sj.job, 1, 16) AS "
      "short_id, sj.label, j.state";
  for (const auto& factor : factors) {
    const std::string column = kFixed.count(factor) != 0 ? "factor:" + factor : factor;
    sql += ",\n  MAX(CASE WHEN f.factor = " + quote_literal(factor) +
           " THEN COALESCE(f.value_num, f.value_text) END) AS " + quote_identifier(column);
  }
  sql +=
      "\nFROM study_jobs sj JOIN jobs j ON j.id = sj.job LEFT JOIN job_factors f ON f.job = "
      "sj.job\nGROUP BY sj.study, sj.job";
  exec("DROP VIEW IF EXISTS jobs_wide");
  exec(sql);
}

JobState ResultsDatabase::Impl::state_of(const std::string& id) {
  Statement statement = prepare("SELECT state FROM jobs WHERE id = ?1");
  statement.bind(1, id);
  if (!statement.step()) {
    throw drumix::Error(path, "no job " + id + " in the database", drumix::Error::Kind::kInternal);
  }
  return job_state_from_string(statement.text(0));
}

void ResultsDatabase::Impl::log(const std::string& id, const std::string& event,
                                const std::string& detail) {
  Statement statement = prepare(std::string("INSERT INTO job_events (job, at, event, detail) "
                                            "VALUES (?1, ") +
                                kNow + ", ?2, ?3)");
  statement.bind(1, id).bind(2, event).bind(3, detail).run();
}

void ResultsDatabase::Impl::set_state_from_running(const std::string& id, JobState state,
                                                   const std::string& event,
                                                   const std::string& detail) {
  const JobState current = state_of(id);
  if (current != JobState::kRunning) {
    throw drumix::Error(path,
                        "job " + id + " is " + std::string(to_string(current)) +
                            ", not running: it cannot become " + std::string(to_string(state)),
                        drumix::Error::Kind::kInternal);
  }
  Statement statement =
      prepare(std::string("UPDATE jobs SET state = ?2, updated_at = ") + kNow +
              ", finished_at = CASE WHEN ?2 = 'interrupted' THEN NULL ELSE " + kNow +
              " END, error = CASE WHEN ?2 = 'failed' THEN ?3 ELSE error END WHERE id = ?1");
  statement.bind(1, id).bind(2, to_string(state)).bind(3, detail).run();
  log(id, event, detail);
}

void ResultsDatabase::Impl::insert_samples(const std::string& id,
                                           const std::vector<Sample>& samples) {
  state_of(id);  // a clear "no job" instead of a foreign-key failure
  Statement statement = prepare(
      "INSERT INTO samples (job, t, index_name, region, value) VALUES (?1, ?2, ?3, ?4, ?5)");
  for (const Sample& sample : samples) {
    // SQLite stores NaN as NULL: say which sample instead of "NOT NULL constraint failed".
    if (!std::isfinite(sample.t) || !std::isfinite(sample.value)) {
      throw drumix::Error(path,
                          "job " + id + ": the " + sample.index_name + " sample of " +
                              sample.region + " at t = " + format_real(sample.t) +
                              " s is not a finite number",
                          drumix::Error::Kind::kInternal);
    }
    statement.bind(1, id)
        .bind(2, sample.t)
        .bind(3, sample.index_name)
        .bind(4, sample.region)
        .bind(5, sample.value)
        .run();
  }
}

ResultsDatabase::ResultsDatabase(const std::string& path, Mode mode)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->mode = mode;
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw drumix::Error(path, "is a folder, not a results database");
  }
  if (mode == Mode::kReadOnly && !std::filesystem::exists(path, error)) {
    throw drumix::Error(path, "no such results database");
  }
  // A reader must leave no file behind. A WAL database that nobody has open has no -wal file,
  // and nothing of it lives outside the main file: it is read as immutable (no -shm, no -wal,
  // no locks), which also works on read-only media and in folders the reader cannot write.
  // While a -wal file exists (a study being written, or a writer killed before it could fold
  // the log in) its transactions are part of the database: the reader opens it the ordinary way.
  const bool immutable = mode == Mode::kReadOnly && !std::filesystem::exists(path + "-wal", error);
  const int flags = mode == Mode::kReadOnly
                        ? SQLITE_OPEN_READONLY | (immutable ? SQLITE_OPEN_URI : 0)
                        : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  const std::string name = immutable ? immutable_uri(path) : path;
  if (sqlite3_open_v2(name.c_str(), &impl_->db, flags, nullptr) != SQLITE_OK) {
    impl_->fail("cannot open the database", drumix::Error::Kind::kInput);
  }
  if (mode == Mode::kReadWrite && sqlite3_db_readonly(impl_->db, "main") == 1) {
    // SQLite quietly falls back to reading a file it may not write: say so now, not at the first
    // sample the study wants to record.
    throw drumix::Error(path,
                        "cannot write the database (a read-only file or filesystem); `status`, "
                        "`query` and `report` can read it where it is");
  }
  sqlite3_busy_timeout(impl_->db, kBusyTimeoutMs);
  // Defensive mode: no writable_schema and no other ways of corrupting the file from SQL.
  sqlite3_db_config(impl_->db, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
  try {
    impl_->exec("PRAGMA foreign_keys = ON");
    std::int64_t version = 0;
    try {
      version = impl_->pragma_integer("user_version");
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
      impl_->fail("not an SQLite database", drumix::Error::Kind::kInput);
    }
    impl_->check_identity(version);
    impl_->version_at_open = version;
    impl_->check_integrity();  // before anything is written into a damaged file
    if (mode == Mode::kReadOnly) {
      impl_->exec("PRAGMA query_only = 1");
      sqlite3_set_authorizer(impl_->db, read_only_authorizer, nullptr);
    } else {
      // WAL: readers (drumix status, query, report) never block the coordinator's writes, and a
      // killed writer leaves the last committed transaction intact. NORMAL sync is durable
      // against process crashes; only an OS crash may lose the last transactions, never
      // consistency.
      if (impl_->pragma_text("journal_mode = WAL") != "wal") {
        throw drumix::Error(path,
                            "cannot switch the database to WAL mode (a network file "
                            "system?)");
      }
      impl_->exec("PRAGMA synchronous = NORMAL");
      impl_->migrate(version);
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

const std::string& ResultsDatabase::path() const { return impl_->path; }
ResultsDatabase::Mode ResultsDatabase::mode() const { return impl_->mode; }
int ResultsDatabase::schema_version() const {
  return static_cast<int>(impl_->pragma_integer("user_version"));
}
int ResultsDatabase::schema_version_at_open() const {
  return static_cast<int>(impl_->version_at_open);
}
std::string ResultsDatabase::journal_mode() const { return impl_->pragma_text("journal_mode"); }

ResultsDatabase::Transaction::Transaction(ResultsDatabase& database)
    : database_(&database), depth_(database.impl_->depth) {
  database.impl_->require_writable();
  database.impl_->exec(depth_ == 0 ? std::string("BEGIN IMMEDIATE")
                                   : "SAVEPOINT drumix_" + std::to_string(depth_));
  ++database.impl_->depth;
}

void ResultsDatabase::Transaction::commit() {
  if (done_) return;
  database_->impl_->exec(depth_ == 0 ? std::string("COMMIT")
                                     : "RELEASE drumix_" + std::to_string(depth_));
  done_ = true;
}

ResultsDatabase::Transaction::~Transaction() {
  Impl& impl = *database_->impl_;
  --impl.depth;
  if (done_) return;
  // Errors are ignored: a failed statement may already have ended the transaction, and a
  // destructor must not throw while an exception unwinds.
  if (depth_ == 0) {
    if (sqlite3_get_autocommit(impl.db) == 0) {
      sqlite3_exec(impl.db, "ROLLBACK", nullptr, nullptr, nullptr);
    }
  } else {
    const std::string name = "drumix_" + std::to_string(depth_);
    sqlite3_exec(impl.db, ("ROLLBACK TO " + name + "; RELEASE " + name).c_str(), nullptr, nullptr,
                 nullptr);
  }
}

void ResultsDatabase::register_study(const std::string& name, const std::string& file,
                                     const std::string& spec_json,
                                     const std::vector<std::string>& factors) {
  for (std::size_t i = 0; i < factors.size(); ++i) {
    if (std::find(factors.begin(), factors.begin() + static_cast<std::ptrdiff_t>(i), factors[i]) !=
        factors.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw drumix::Error(impl_->path,
                          "study " + name + " lists the factor " + factors[i] + " twice",
                          drumix::Error::Kind::kInternal);
    }
  }
  Transaction transaction(*this);
  impl_
      ->prepare(std::string("INSERT INTO studies (name, file, spec_json, created_at, updated_at) "
                            "VALUES (?1, ?2, ?3, ") +
                kNow + ", " + kNow +
                ") ON CONFLICT (name) DO UPDATE SET file = excluded.file, spec_json = "
                "excluded.spec_json, updated_at = excluded.updated_at")
      .bind(1, name)
      .bind(2, file)
      .bind(3, spec_json)
      .run();
  impl_->prepare("DELETE FROM study_factors WHERE study = ?1").bind(1, name).run();
  for (std::size_t i = 0; i < factors.size(); ++i) {
    impl_->prepare("INSERT INTO study_factors (study, factor, position) VALUES (?1, ?2, ?3)")
        .bind(1, name)
        .bind(2, factors[i])
        .bind(3, static_cast<std::int64_t>(i))
        .run();
  }
  impl_->rebuild_jobs_wide();
  transaction.commit();
}

void ResultsDatabase::register_blocks(const std::string& study,
                                      const std::vector<BlockRecord>& blocks,
                                      const std::vector<BlockMember>& members) {
  Transaction transaction(*this);
  // The design may have changed since the last registration: its blocks are written anew.
  impl_->prepare("DELETE FROM study_blocks WHERE study = ?1").bind(1, study).run();
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const BlockRecord& block = blocks[b];
    impl_->prepare("INSERT INTO study_blocks (study, block, label, kind) VALUES (?1, ?2, ?3, ?4)")
        .bind(1, study)
        .bind(2, static_cast<std::int64_t>(b) + kStoredNumberBase)
        .bind(3, block.label)
        .bind(4, block.kind)
        .run();
    for (std::size_t f = 0; f < block.factors.size(); ++f) {
      const BlockFactor& factor = block.factors[f];
      for (std::size_t l = 0; l < factor.levels.size(); ++l) {
        impl_
            ->prepare(
                "INSERT INTO block_factors (study, block, factor, factor_position, "
                "level_position, level_text, level_num) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)")
            .bind(1, study)
            .bind(2, static_cast<std::int64_t>(b) + kStoredNumberBase)
            .bind(3, factor.factor)
            .bind(4, static_cast<std::int64_t>(f))
            .bind(5, static_cast<std::int64_t>(l))
            .bind(6, factor.levels[l].text)
            .bind(7, factor.levels[l].number)
            .run();
      }
    }
  }
  for (const BlockMember& member : members) {
    // A job twice in one block (two cases resolving to the same spec) keeps its first case.
    impl_
        ->prepare(
            "INSERT INTO block_jobs (study, block, job, label, case_label, replicate, position) "
            "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7) ON CONFLICT (study, block, job) DO NOTHING")
        .bind(1, study)
        .bind(2, static_cast<std::int64_t>(member.block) + kStoredNumberBase)
        .bind(3, member.job)
        .bind(4, member.label)
        .bind(5, member.case_label.empty() ? member.label : member.case_label)
        .bind(6, static_cast<std::int64_t>(member.replicate) + kStoredNumberBase)
        .bind(7, static_cast<std::int64_t>(member.position))
        .run();
  }
  transaction.commit();
}

std::vector<BlockRecord> ResultsDatabase::blocks(const std::string& study) const {
  std::vector<BlockRecord> blocks;
  // A stored number as an index into `blocks`; a number out of range is a damaged database.
  const auto block_index = [&](std::int64_t number) {
    if (number < kStoredNumberBase ||
        number - kStoredNumberBase >= static_cast<std::int64_t>(blocks.size())) {
      throw drumix::Error(impl_->path,
                          fmt::format("block {} of study '{}' is not one of its {} "
                                      "blocks",
                                      number, study, blocks.size()),
                          drumix::Error::Kind::kInput);
    }
    return static_cast<std::size_t>(number - kStoredNumberBase);
  };
  Statement statement =
      impl_->prepare("SELECT label, kind FROM study_blocks WHERE study = ?1 ORDER BY block");
  statement.bind(1, study);
  while (statement.step()) blocks.push_back({statement.text(0), statement.text(1), {}, {}});
  Statement factors = impl_->prepare(
      "SELECT block, factor, level_text, level_num FROM block_factors WHERE study = ?1 ORDER BY "
      "block, factor_position, level_position");
  factors.bind(1, study);
  while (factors.step()) {
    auto& block = blocks[block_index(factors.integer(0))];
    const std::string name = factors.text(1);
    if (block.factors.empty() || block.factors.back().factor != name) {
      block.factors.push_back({name, {}});
    }
    block.factors.back().levels.push_back({factors.text(2), factors.optional_real(3)});
  }
  Statement jobs = impl_->prepare(
      "SELECT block, job, label, case_label, replicate FROM block_jobs WHERE study = ?1 ORDER BY "
      "block, position");
  jobs.bind(1, study);
  while (jobs.step()) {
    const std::int64_t replicate = jobs.integer(4) - kStoredNumberBase;
    blocks[block_index(jobs.integer(0))].jobs.push_back(
        {jobs.text(1), jobs.text(2), jobs.text(3),
         static_cast<std::size_t>(std::max<std::int64_t>(replicate, 0))});
  }
  return blocks;
}

void ResultsDatabase::register_published(const std::string& study,
                                         const std::optional<PublishedRecord>& record) {
  Transaction transaction(*this);
  impl_->prepare("DELETE FROM study_published WHERE study = ?1").bind(1, study).run();
  if (record) {
    impl_
        ->prepare(
            "INSERT INTO study_published (study, source, note, scope) VALUES (?1, ?2, ?3, ?4)")
        .bind(1, study)
        .bind(2, record->source)
        .bind(3, record->note)
        .bind(4, record->scope)
        .run();
    for (std::size_t k = 0; k < record->findings.size(); ++k) {
      const PublishedFindingRecord& f = record->findings[k];
      impl_
          ->prepare(
              "INSERT INTO published_findings (study, position, block, block_label, factor, "
              "kind, index_name, level_text, reference_text, given_json, value, quote, "
              "where_text) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)")
          .bind(1, study)
          .bind(2, static_cast<std::int64_t>(k))
          .bind(3, static_cast<std::int64_t>(f.block) + kStoredNumberBase)
          .bind(4, f.block_label)
          .bind(5, f.factor)
          .bind(6, f.kind)
          .bind(7, f.index_name)
          .bind(8, f.level)
          .bind(9, f.reference)
          .bind(10, f.given_json)
          .bind(11, f.value)
          .bind(12, f.quote)
          .bind(13, f.where)
          .run();
    }
  }
  transaction.commit();
}

std::optional<PublishedRecord> ResultsDatabase::published(const std::string& study) const {
  std::optional<PublishedRecord> record;
  {
    Statement statement =
        impl_->prepare("SELECT source, note, scope FROM study_published WHERE study = ?1");
    statement.bind(1, study);
    if (!statement.step()) return std::nullopt;
    record = PublishedRecord{statement.text(0), statement.text(1), statement.text(2), {}};
  }
  Statement findings = impl_->prepare(
      "SELECT block, block_label, factor, kind, index_name, level_text, reference_text, "
      "given_json, value, quote, where_text FROM published_findings WHERE study = ?1 ORDER BY "
      "position");
  findings.bind(1, study);
  while (findings.step()) {
    const auto optional_text = [&](int column) {
      return findings.is_null(column) ? std::nullopt
                                      : std::optional<std::string>(findings.text(column));
    };
    record->findings.push_back({static_cast<std::size_t>(std::max<std::int64_t>(
                                    findings.integer(0) - kStoredNumberBase, 0)),
                                findings.text(1), findings.text(2), findings.text(3),
                                findings.text(4), optional_text(5), optional_text(6),
                                findings.text(7), findings.optional_real(8), findings.text(9),
                                findings.text(10)});
  }
  return record;
}

namespace {
StudyRecord read_study(const Statement& statement) {
  return StudyRecord{statement.text(0), statement.text(1), statement.text(2), statement.text(3),
                     statement.text(4)};
}
}  // namespace

std::optional<StudyRecord> ResultsDatabase::study(const std::string& name) const {
  Statement statement = impl_->prepare(
      "SELECT name, file, spec_json, created_at, updated_at FROM studies WHERE name = ?1");
  statement.bind(1, name);
  if (!statement.step()) return std::nullopt;
  return read_study(statement);
}

std::vector<StudyRecord> ResultsDatabase::studies() const {
  Statement statement = impl_->prepare(
      "SELECT name, file, spec_json, created_at, updated_at FROM studies ORDER BY rowid");
  std::vector<StudyRecord> out;
  while (statement.step()) out.push_back(read_study(statement));
  return out;
}

std::vector<std::string> ResultsDatabase::study_factors(const std::string& name) const {
  Statement statement =
      impl_->prepare("SELECT factor FROM study_factors WHERE study = ?1 ORDER BY position");
  statement.bind(1, name);
  std::vector<std::string> out;
  while (statement.step()) out.push_back(statement.text(0));
  return out;
}

std::vector<std::string> ResultsDatabase::keep_only_study_jobs(
    const std::string& study, const std::vector<std::string>& ids) {
  const std::set<std::string> keep(ids.begin(), ids.end());
  Transaction transaction(*this);
  std::vector<std::string> unlisted;
  {
    Statement listed =
        impl_->prepare("SELECT job FROM study_jobs WHERE study = ?1 ORDER BY position");
    listed.bind(1, study);
    while (listed.step()) {
      if (!keep.count(listed.text(0))) unlisted.push_back(listed.text(0));
    }
  }
  for (const std::string& id : unlisted) {
    impl_->prepare("DELETE FROM study_jobs WHERE study = ?1 AND job = ?2")
        .bind(1, study)
        .bind(2, id)
        .run();
  }
  transaction.commit();
  return unlisted;
}

void ResultsDatabase::upsert_job(const std::string& study, const JobRecord& job) {
  if (job.id.empty()) {
    throw drumix::Error(impl_->path, "a job needs an id", drumix::Error::Kind::kInternal);
  }
  Transaction transaction(*this);
  if (!this->study(study)) {
    throw drumix::Error(impl_->path, "study " + study + " is not registered",
                        drumix::Error::Kind::kInternal);
  }
  impl_
      ->prepare(std::string("INSERT INTO jobs (id, spec_json, particles, steps, time_step, "
                            "estimated_core_hours, sample_times, created_at, updated_at) VALUES "
                            "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ") +
                kNow + ", " + kNow +
                ") ON CONFLICT (id) DO UPDATE SET spec_json = excluded.spec_json, particles = "
                "COALESCE(excluded.particles, particles), steps = COALESCE(excluded.steps, "
                "steps), time_step = COALESCE(excluded.time_step, time_step), "
                "estimated_core_hours = COALESCE(excluded.estimated_core_hours, "
                "estimated_core_hours), sample_times = COALESCE(excluded.sample_times, "
                "sample_times), updated_at = excluded.updated_at")
      .bind(1, job.id)
      .bind(2, job.spec_json)
      .bind(3, job.particles)
      .bind(4, job.steps)
      .bind(5, job.time_step)
      .bind(6, job.estimated_core_hours)
      .bind(7, job.sample_times)
      .run();
  impl_
      ->prepare(
          "INSERT INTO study_jobs (study, job, label, position) VALUES (?1, ?2, ?3, (SELECT "
          "COALESCE(MAX(position), 0) + 1 FROM study_jobs WHERE study = ?1)) ON CONFLICT "
          "(study, job) DO UPDATE SET label = excluded.label")
      .bind(1, study)
      .bind(2, job.id)
      .bind(3, job.label)
      .run();
  for (const JobFactor& factor : job.factors) {
    impl_
        ->prepare(
            "INSERT INTO job_factors (job, factor, value_text, value_num) VALUES (?1, ?2, ?3, "
            "?4) ON CONFLICT (job, factor) DO UPDATE SET value_text = excluded.value_text, "
            "value_num = excluded.value_num")
        .bind(1, job.id)
        .bind(2, factor.factor)
        .bind(3, factor.text)
        .bind(4, factor.number)
        .run();
  }
  transaction.commit();
}

void ResultsDatabase::mark_running(const std::string& id, const std::string& worker) {
  Transaction transaction(*this);
  const JobState current = impl_->state_of(id);
  if (current == JobState::kRunning || current == JobState::kDone) {
    throw drumix::Error(
        impl_->path,
        "job " + id + " is " + std::string(to_string(current)) + " and cannot be started again",
        drumix::Error::Kind::kInternal);
  }
  impl_
      ->prepare(std::string("UPDATE jobs SET state = 'running', attempts = attempts + 1, worker "
                            "= ?2, started_at = ") +
                kNow + ", finished_at = NULL, error = NULL, progress = 0, updated_at = " + kNow +
                " WHERE id = ?1")
      .bind(1, id)
      .bind(2, worker)
      .run();
  Statement attempts = impl_->prepare("SELECT attempts FROM jobs WHERE id = ?1");
  attempts.bind(1, id).step();
  impl_->log(id, "started", "attempt " + std::to_string(attempts.integer(0)) + " on " + worker);
  transaction.commit();
}

void ResultsDatabase::update_progress(const std::string& id, double progress) {
  if (!(progress >= 0.0 && progress <= 1.0)) {
    throw drumix::Error(impl_->path, "job progress " + format_real(progress) + " is outside 0-1",
                        drumix::Error::Kind::kInternal);
  }
  Transaction transaction(*this);
  if (impl_->state_of(id) != JobState::kRunning) {
    throw drumix::Error(impl_->path, "job " + id + " is not running",
                        drumix::Error::Kind::kInternal);
  }
  impl_
      ->prepare(std::string("UPDATE jobs SET progress = ?2, updated_at = ") + kNow +
                " WHERE id = ?1")
      .bind(1, id)
      .bind(2, progress)
      .run();
  transaction.commit();
}

void ResultsDatabase::mark_done(const std::string& id, const JobSummary& summary) {
  Transaction transaction(*this);
  impl_->set_state_from_running(id, JobState::kDone, "done",
                                "wall " + format_real(summary.wall_seconds) + " s");
  impl_
      ->prepare(
          "UPDATE jobs SET progress = 1, particles = ?2, steps = ?3, time_step = ?4, "
          "wall_seconds = ?5, error = NULL WHERE id = ?1")
      .bind(1, id)
      .bind(2, summary.particles)
      .bind(3, summary.steps)
      .bind(4, summary.time_step)
      .bind(5, summary.wall_seconds)
      .run();
  // What the job holds now is its whole series: a row lost later shows in job_series.
  impl_
      ->prepare(
          "UPDATE jobs SET sample_rows = (SELECT COUNT(*) FROM samples WHERE job = ?1) WHERE id = "
          "?1")
      .bind(1, id)
      .run();
  transaction.commit();
}

void ResultsDatabase::mark_failed(const std::string& id, const std::string& error) {
  Transaction transaction(*this);
  impl_->set_state_from_running(id, JobState::kFailed, "failed", error);
  transaction.commit();
}

void ResultsDatabase::mark_interrupted(const std::string& id, const std::string& reason) {
  Transaction transaction(*this);
  impl_->set_state_from_running(id, JobState::kInterrupted, "interrupted", reason);
  transaction.commit();
}

void ResultsDatabase::reopen(const std::string& id, const std::string& reason) {
  Transaction transaction(*this);
  const JobState current = impl_->state_of(id);
  if (current != JobState::kDone) {
    throw drumix::Error(impl_->path,
                        "job " + id + " is " + std::string(to_string(current)) +
                            ", not done, and cannot be reopened",
                        drumix::Error::Kind::kInternal);
  }
  impl_
      ->prepare(std::string("UPDATE jobs SET state = 'pending', progress = 0, updated_at = ") +
                kNow + " WHERE id = ?1")
      .bind(1, id)
      .run();
  impl_->log(id, "reopened", reason);
  transaction.commit();
}

int ResultsDatabase::interrupt_running_jobs(const std::string& reason) {
  Transaction transaction(*this);
  std::vector<std::string> ids;
  {
    Statement statement = impl_->prepare("SELECT id FROM jobs WHERE state = 'running'");
    while (statement.step()) ids.push_back(statement.text(0));
  }
  for (const auto& id : ids) {
    impl_->set_state_from_running(id, JobState::kInterrupted, "interrupted", reason);
  }
  transaction.commit();
  return static_cast<int>(ids.size());
}

void ResultsDatabase::log_event(const std::string& id, const std::string& event,
                                const std::string& detail) {
  Transaction transaction(*this);
  impl_->state_of(id);
  impl_->log(id, event, detail);
  transaction.commit();
}

namespace {

constexpr const char* kJobColumns =
    "j.id, sj.study, sj.label, j.spec_json, j.state, j.attempts, j.worker, j.started_at, "
    "j.finished_at, j.error, j.particles, j.steps, j.time_step, j.wall_seconds, j.progress, "
    "j.estimated_core_hours, j.sample_times, (SELECT COUNT(DISTINCT s.t) FROM samples s WHERE "
    "s.job = j.id), j.sample_rows, (SELECT COUNT(*) FROM samples s WHERE s.job = j.id)";

JobRecord read_job(const Statement& s) {
  JobRecord job;
  job.id = s.text(0);
  job.study = s.text(1);
  job.label = s.text(2);
  job.spec_json = s.text(3);
  job.state = job_state_from_string(s.text(4));
  job.attempts = static_cast<int>(s.integer(5));
  job.worker = s.text(6);
  job.started_at = s.text(7);
  job.finished_at = s.text(8);
  job.error = s.text(9);
  job.particles = s.optional_integer(10);
  job.steps = s.optional_integer(11);
  job.time_step = s.optional_real(12);
  job.wall_seconds = s.optional_real(13);
  job.progress = s.real(14);
  job.estimated_core_hours = s.optional_real(15);
  job.sample_times = s.optional_integer(16);
  job.recorded_times = s.integer(17);
  job.sample_rows = s.optional_integer(18);
  job.recorded_rows = s.integer(19);
  return job;
}

}  // namespace

std::string JobRecord::series_shortfall() const {
  if (sample_times && recorded_times != *sample_times) {
    return fmt::format("{} of {} sample times", recorded_times, *sample_times);
  }
  if (sample_rows && recorded_rows != *sample_rows) {
    return fmt::format("{} of {} sample rows", recorded_rows, *sample_rows);
  }
  return "the whole series";
}

std::vector<JobRecord> ResultsDatabase::jobs(const std::string& study) const {
  std::vector<JobRecord> out;
  {
    Statement statement =
        impl_->prepare(std::string("SELECT ") + kJobColumns +
                       " FROM study_jobs sj JOIN jobs j ON j.id = sj.job WHERE sj.study = ?1 "
                       "ORDER BY sj.position");
    statement.bind(1, study);
    while (statement.step()) out.push_back(read_job(statement));
  }
  for (auto& job : out) {
    // The study's factors in design order, then any a job has from other studies.
    Statement statement = impl_->prepare(
        "SELECT f.factor, f.value_text, f.value_num FROM job_factors f LEFT JOIN study_factors "
        "sf ON sf.study = ?2 AND sf.factor = f.factor WHERE f.job = ?1 ORDER BY sf.position IS "
        "NULL, sf.position, f.factor");
    statement.bind(1, job.id).bind(2, study);
    while (statement.step()) {
      job.factors.push_back(
          JobFactor{statement.text(0), statement.text(1), statement.optional_real(2)});
    }
  }
  return out;
}

std::optional<JobRecord> ResultsDatabase::job(const std::string& id) const {
  std::optional<JobRecord> job;
  {
    Statement statement =
        impl_->prepare(std::string("SELECT ") + kJobColumns +
                       " FROM jobs j LEFT JOIN study_jobs sj ON sj.job = j.id WHERE j.id = ?1 "
                       "ORDER BY sj.study LIMIT 1");
    statement.bind(1, id);
    if (!statement.step()) return std::nullopt;
    job = read_job(statement);
  }
  Statement statement = impl_->prepare(
      "SELECT f.factor, f.value_text, f.value_num FROM job_factors f LEFT JOIN study_factors sf "
      "ON sf.study = ?2 AND sf.factor = f.factor WHERE f.job = ?1 ORDER BY sf.position IS NULL, "
      "sf.position, f.factor");
  statement.bind(1, id).bind(2, job->study);
  while (statement.step()) {
    job->factors.push_back(
        JobFactor{statement.text(0), statement.text(1), statement.optional_real(2)});
  }
  return job;
}

std::vector<JobEvent> ResultsDatabase::events(const std::string& id) const {
  Statement statement =
      impl_->prepare("SELECT at, event, detail FROM job_events WHERE job = ?1 ORDER BY seq");
  statement.bind(1, id);
  std::vector<JobEvent> out;
  while (statement.step()) {
    out.push_back(JobEvent{statement.text(0), statement.text(1), statement.text(2)});
  }
  return out;
}

void ResultsDatabase::record_samples(const std::string& id, const std::vector<Sample>& samples) {
  Transaction transaction(*this);
  impl_->insert_samples(id, samples);
  transaction.commit();
}

void ResultsDatabase::replace_samples_from(const std::string& id, double t0,
                                           const std::vector<Sample>& samples) {
  for (const Sample& sample : samples) {
    if (!(sample.t >= t0)) {
      throw drumix::Error(impl_->path,
                          "a replacement sample at t = " + format_real(sample.t) +
                              " s lies before the resume time " + format_real(t0) + " s",
                          drumix::Error::Kind::kInternal);
    }
  }
  Transaction transaction(*this);
  impl_->state_of(id);
  impl_->prepare("DELETE FROM samples WHERE job = ?1 AND t >= ?2").bind(1, id).bind(2, t0).run();
  const int removed = sqlite3_changes(impl_->db);
  impl_->insert_samples(id, samples);
  impl_->log(id, "samples_replaced",
             "from t = " + format_real(t0) + " s: " + std::to_string(removed) + " removed, " +
                 std::to_string(samples.size()) + " written");
  transaction.commit();
}

ResultsDatabase::SampleTimes ResultsDatabase::sample_times_before(const std::string& id,
                                                                  double t_end) const {
  Statement statement =
      impl_->prepare("SELECT COUNT(DISTINCT t), MAX(t) FROM samples WHERE job = ?1 AND t < ?2");
  statement.bind(1, id).bind(2, t_end);
  SampleTimes times;
  if (statement.step()) {
    times.count = statement.integer(0);
    times.last = statement.optional_real(1).value_or(std::numeric_limits<double>::quiet_NaN());
  }
  return times;
}

std::vector<Sample> ResultsDatabase::samples(const std::string& id) const {
  Statement statement = impl_->prepare(
      "SELECT t, index_name, region, value FROM samples WHERE job = ?1 ORDER BY t, index_name, "
      "region");
  statement.bind(1, id);
  std::vector<Sample> out;
  while (statement.step()) {
    out.push_back(
        Sample{statement.real(0), statement.text(1), statement.text(2), statement.real(3)});
  }
  return out;
}

QueryResult ResultsDatabase::query(const std::string& sql) {
  sqlite3_stmt* raw = nullptr;
  const char* tail = nullptr;
  const int prepared =
      sqlite3_prepare_v2(impl_->db, sql.c_str(), static_cast<int>(sql.size()), &raw, &tail);
  if (prepared != SQLITE_OK) impl_->fail_query(prepared);
  StatementPtr statement(raw);
  if (statement == nullptr) throw drumix::Error(impl_->path, "no SQL statement given");
  for (const char* c = tail; c != nullptr && *c != '\0'; ++c) {
    if (*c != ';' && *c != ' ' && *c != '\n' && *c != '\t' && *c != '\r') {
      throw drumix::Error(impl_->path, "one SQL statement at a time, please");
    }
  }
  QueryResult result;
  const int columns = sqlite3_column_count(raw);
  for (int c = 0; c < columns; ++c) result.columns.emplace_back(sqlite3_column_name(raw, c));
  while (true) {
    const int code = sqlite3_step(raw);
    if (code == SQLITE_DONE) break;
    if (code != SQLITE_ROW) impl_->fail_query(code);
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
          cell.text = format_real(sqlite3_column_double(raw, c));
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
