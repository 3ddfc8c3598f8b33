#include "store/results_schema.h"

#include <algorithm>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "store/sqlite_connection.h"

namespace store {

namespace {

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

constexpr int kLatestVersion = kMigrations[std::size(kMigrations) - 1].version;
static_assert(kLatestVersion == kResultsSchemaVersion,
              "a schema version needs its migration step, and the last step is the current one");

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

void check_identity(SqliteConnection& connection, std::int64_t version, bool read_only) {
  const std::string& path = connection.path();
  const std::int64_t application = connection.pragma_integer("application_id");
  if (application != 0 && application != kResultsApplicationId) {
    throw drumix::Error(path, "not a drumix results database (another program's SQLite file)");
  }
  if (application == 0) {
    Statement count = connection.prepare("SELECT COUNT(*) FROM sqlite_schema");
    const bool empty = count.step() && count.integer(0) == 0;
    if (!empty || version != 0) {
      throw drumix::Error(path, "not a drumix results database (an SQLite file with other tables)");
    }
    if (read_only) {
      throw drumix::Error(path, "not a drumix results database (an empty SQLite file)");
    }
  }
  if (version > kResultsSchemaVersion) {
    throw drumix::Error(path, "written by a newer drumix (schema version " +
                                  std::to_string(version) + "; this drumix knows up to " +
                                  std::to_string(kResultsSchemaVersion) + ")");
  }
  if (read_only && version < kResultsSchemaVersion) {
    throw drumix::Error(
        path, "written by an older drumix (schema version " + std::to_string(version) +
                  ", or its creation or upgrade was cut short, by a full disk "
                  "say): `drumix upgrade --db " +
                  path + "` brings it to version " + std::to_string(kResultsSchemaVersion) +
                  " without running anything, as does `drumix run` on its study "
                  "(finished jobs are kept either way)");
  }
}

void migrate(SqliteConnection& connection, std::int64_t from) {
  for (const Migration& step : kMigrations) {
    if (step.version <= from) continue;
    connection.exec("BEGIN IMMEDIATE");
    try {
      connection.exec(step.sql);
      connection.exec("PRAGMA user_version = " + std::to_string(step.version));
      connection.exec("PRAGMA application_id = " + std::to_string(kResultsApplicationId));
      connection.exec("COMMIT");
    } catch (...) {
      connection.exec_quietly("ROLLBACK");
      throw;
    }
  }
}

void rebuild_jobs_wide(SqliteConnection& connection) {
  // Columns in the order studies were first registered (studies keeps its rowid for this: an
  // upsert leaves it unchanged), each study's factors in design order.
  std::vector<std::string> factors;
  {
    Statement statement = connection.prepare(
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
  connection.exec("DROP VIEW IF EXISTS jobs_wide");
  connection.exec(sql);
}

}  // namespace store
