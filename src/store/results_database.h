#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "store/query_result.h"
#include "store/results_schema.h"

namespace store {

// The results database of a study (SQLite, `results/<study>/study.sqlite`): studies, jobs and
// their states, factor values and index samples, plus views for the common questions. A user can
// open it with the sqlite3 shell; `SELECT * FROM about` describes every table and view.
//
// Schema (version kResultsSchemaVersion, in `PRAGMA user_version`; `PRAGMA application_id` is
// kResultsApplicationId):
//   studies(name PK, file, spec_json, created_at, updated_at)
//   study_factors(study, factor, position)           the factor names of each study's design
//   jobs(id PK, spec_json, state, attempts, worker, started_at, finished_at, error, particles,
//        steps, time_step, wall_seconds, progress, estimated_core_hours, created_at, updated_at,
//        sample_times (version 3), sample_rows (version 6))
//   study_jobs(study, job, label, position)          which jobs make up a study, and their labels
//   job_factors(job, factor, value_text, value_num)  long form: one row per job and factor
//   samples(job, t, index_name, region, value)       long form: one row per index sample
//   study_blocks(study, block, label, kind)           the design's blocks (version 4)
//   block_factors(study, block, factor, ..., level_text, level_num)   each block's levels
//   block_jobs(study, block, job, label, position)    which jobs make up each block
//   study_published(study, source, note, scope)       a published source (version 5)
//   published_findings(study, position, block, ...)   what it reports about the blocks
//   job_events(seq, job, at, event, detail)          log: starts, failures, resumes, ...
//   about(name, kind, description)
//   units(name, unit, description)                   the unit of each dimensioned column and
//                                                     index (version 6)
// Views: job_overview, job_factor_table, jobs_wide (one column per factor of every registered
// study), index_summary (per job, index and region: mean, final, maximum, time to 90 %),
// job_fill (version 2: per job, the fill its bed got when rotation started), job_series
// (version 3: per job, the sample times expected and recorded, and whether the series is whole),
// block_index_summary and block_jobs_wide (version 4: per design block and case).
// Blocks and replicates are numbered from 1 in the database (version 6; from 0 before), as in the
// case labels and the report's block_<N>_* files; the structs below count them from 0.
//
// A job id is a content hash of the job's resolved spec, so the same job can belong to several
// studies kept in one database: jobs are stored once (their results are the same) and
// study_jobs holds the membership with the label each study gives the job.
//
// Times (started_at, ...) are UTC text, "2024-05-01T12:00:00.000Z". Sample times t are simulated
// seconds. One writer process at a time (the study's coordinator); readers may run alongside
// (WAL mode). Every write is one transaction. Throws drumix::Error whose `where` is the database
// file.
//
// The schema's SQL and migrations live in store/results_schema.cpp, the SQLite wrapper in
// store/sqlite_connection.cpp, and the methods below by the records they read and write:
// store/study_records.cpp, job_records.cpp, run_records.cpp (a job's states and events),
// sample_records.cpp (samples, series and their summaries), block_records.cpp (blocks and
// published findings).

enum class JobState { kPending, kRunning, kDone, kFailed, kInterrupted };

// "pending", "running", "done", "failed", "interrupted": the spelling in the `state` column.
std::string_view to_string(JobState state);
// Throws drumix::Error (kInternal) for any other text.
JobState job_state_from_string(std::string_view text);

// One factor value of a job. `text` is the value as written for people (a string's characters,
// any other JSON value as JSON); `number` is set when the value is a number, so that SQL can
// compare and sort it numerically.
struct JobFactor {
  std::string factor;  // the factor's path, e.g. "rotation.rpm"
  std::string text;
  std::optional<double> number;
};

struct StudyRecord {
  std::string name;
  std::string file;       // the study file it was registered from
  std::string spec_json;  // the study file's content (or its resolved form)
  std::string created_at;
  std::string updated_at;
};

struct JobRecord {
  std::string id;     // full hex job id
  std::string study;  // the study it is listed under (the first one, for job(id))
  std::string label;  // its label in that study
  std::string spec_json;
  JobState state = JobState::kPending;
  int attempts = 0;
  std::string worker;       // who ran it last ("host:pid", an MPI rank, ...)
  std::string started_at;   // empty until it starts
  std::string finished_at;  // empty until it ends
  std::string error;        // the last failure's message
  std::optional<std::int64_t> particles;
  std::optional<std::int64_t> steps;
  std::optional<double> time_step;             // [s]
  std::optional<double> wall_seconds;          // [s] of the last run
  double progress = 0.0;                       // share of the job done, 0 to 1
  std::optional<double> estimated_core_hours;  // from `drumix plan`
  // Sample times the job's spec asks for (rotation time 0, every, ...); unknown for a job
  // registered before schema 3. Read back with the distinct times the samples table holds.
  std::optional<std::int64_t> sample_times;
  std::int64_t recorded_times = 0;  // read only
  // The sample rows (one per time, index and region) it held when it was done (schema 6; unknown
  // before), and the rows it holds now (read only).
  std::optional<std::int64_t> sample_rows;
  std::int64_t recorded_rows = 0;
  // A done job whose series is short (samples lost after it ran: a whole sample time, or one
  // index of one region), as far as is known.
  bool incomplete_series() const {
    if (state != JobState::kDone) return false;
    return (sample_times && recorded_times != *sample_times) ||
           (sample_rows && recorded_rows != *sample_rows);
  }
  // What an incomplete series lacks, for messages: "41 of 151 sample times" or, with every time
  // there, "1806 of 1807 sample rows".
  std::string series_shortfall() const;
  std::vector<JobFactor> factors;
};

// What a finished job reports.
struct JobSummary {
  std::int64_t particles = 0;
  std::int64_t steps = 0;
  double time_step = 0.0;     // [s]
  double wall_seconds = 0.0;  // [s]
};

// A block of a study's design (schema version 4): label, kind ("factorial" or "cases"), the
// levels each factor takes in it, and its cases (job id and case label, in design order).
struct BlockLevel {
  std::string text;
  std::optional<double> number;  // when numeric
};
struct BlockFactor {
  std::string factor;
  std::vector<BlockLevel> levels;
};
struct BlockCase {
  std::string job;
  std::string label;
  std::string case_label;     // without the replicate
  std::size_t replicate = 0;  // 0 first (the database's replicate 1)
};
struct BlockRecord {
  std::string label;
  std::string kind;
  std::vector<BlockFactor> factors;
  std::vector<BlockCase> jobs;  // read only: register_blocks takes its members apart
};
struct BlockMember {
  std::size_t block = 0;  // index into the blocks given with it
  std::string job;
  std::string label;          // the case's label in that block (with the replicate)
  std::size_t position = 0;   // the case's place in the block
  std::string case_label;     // without the replicate (empty: the label)
  std::size_t replicate = 0;  // 0 first
};

// What a published source reports about a study's design blocks (schema version 5), for the
// report's comparison. Levels are spelled as block_factors.level_text spells them.
struct PublishedFindingRecord {
  std::size_t block = 0;  // the block's index in the study (from 0; the database's block 1)
  std::string block_label;
  std::string factor;
  std::string kind;  // "percent_change", "optimum" or "spread_bound"
  std::string index_name;
  std::optional<std::string> level;      // percent_change, optimum
  std::optional<std::string> reference;  // percent_change
  std::string given_json = "{}";         // {"bed.dispersity": "mono"}: the other factors' levels
  std::optional<double> value;           // [%]: the change, or the spread's bound
  std::string quote;
  std::string where;
};
struct PublishedRecord {
  std::string source;
  std::string note;
  std::string scope = "numbers";  // or "signs_and_rankings"
  std::vector<PublishedFindingRecord> findings;
};

// One mixing index value at simulated time t [s], for a region of the bed.
struct Sample {
  double t = 0.0;
  std::string index_name;  // e.g. "nn", "lacey_cart_10x10x10"
  std::string region;      // e.g. "bed", "wall"
  double value = 0.0;

  friend bool operator==(const Sample&, const Sample&) = default;
};

struct JobEvent {
  std::string at;
  std::string event;  // "started", "done", "failed", "interrupted", "samples_replaced", ...
  std::string detail;
};

// index_summary's figures of one series (one job, index and region).
struct SeriesSummary {
  std::int64_t samples = 0;
  double mean = 0.0;         // over the samples
  double final_value = 0.0;  // at the last sample time
  double max = 0.0;
  std::optional<double> t90;  // [s]: none when the series never reached 90 % of its final value
};

// A job of a study, in study order, with the summary of one of its series when it has one.
struct StudyJobSummary {
  std::string job;
  std::string label;
  std::optional<SeriesSummary> summary;
};

// One series of a job of a study (a row of study_index_summary).
struct IndexSummaryRow {
  std::string label;
  std::string job;
  std::string index_name;
  std::string region;
  SeriesSummary summary;
};

// One index of one region of a job over rotation time: (t [s], value) in time order.
using IndexSeries = std::vector<std::pair<double, double>>;

class ResultsDatabase {
 public:
  enum class Mode {
    // Creates the file if missing, migrates an older schema, turns on WAL.
    kReadWrite,
    // sqlite3_open_v2(SQLITE_OPEN_READONLY) plus `PRAGMA query_only`, and ATTACH and pragma
    // changes are refused, so query() cannot modify any file. The file must exist and have the
    // current schema.
    kReadOnly,
  };

  // Opens `path`. Refuses a file another program made, a schema newer than this drumix knows
  // ("written by a newer drumix") and, read-only, one older than it (it needs a read-write open
  // to migrate).
  explicit ResultsDatabase(const std::string& path, Mode mode = Mode::kReadWrite);
  ~ResultsDatabase();
  ResultsDatabase(ResultsDatabase&&) noexcept;
  ResultsDatabase& operator=(ResultsDatabase&&) noexcept;
  ResultsDatabase(const ResultsDatabase&) = delete;
  ResultsDatabase& operator=(const ResultsDatabase&) = delete;

  const std::string& path() const;
  Mode mode() const;
  int schema_version() const;  // PRAGMA user_version
  // The version the file had when this connection opened it: older than schema_version() when
  // the open migrated it.
  int schema_version_at_open() const;
  std::string journal_mode() const;  // "wal" once opened read-write

  // Groups writes into one transaction: BEGIN IMMEDIATE (or a SAVEPOINT inside another one);
  // commit() makes them durable; destruction without commit() rolls everything back, so an
  // exception thrown midway leaves nothing half written. Every write method below uses one.
  class Transaction {
   public:
    explicit Transaction(ResultsDatabase& database);
    ~Transaction();
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;
    void commit();

   private:
    ResultsDatabase* database_;
    int depth_;
    bool done_ = false;
  };

  // A study's design blocks and which jobs belong to each (the jobs must be registered). Writing
  // them again replaces them: the design may have changed.
  void register_blocks(const std::string& study, const std::vector<BlockRecord>& blocks,
                       const std::vector<BlockMember>& members);
  std::vector<BlockRecord> blocks(const std::string& study) const;  // with their jobs

  // A study's published source and findings (their blocks registered first); nullopt removes
  // them. Writing them again replaces them, as the study file may have changed; registering the
  // blocks again removes them (they name blocks by number), so write them after the blocks.
  void register_published(const std::string& study, const std::optional<PublishedRecord>& record);
  std::optional<PublishedRecord> published(const std::string& study) const;

  // Studies. Registering again updates file and spec and replaces the factor names (in design
  // order), and rebuilds the jobs_wide view with one column per factor of every study.
  void register_study(const std::string& name, const std::string& file,
                      const std::string& spec_json, const std::vector<std::string>& factors);
  std::optional<StudyRecord> study(const std::string& name) const;
  std::vector<StudyRecord> studies() const;  // in the order first registered
  std::vector<std::string> study_factors(const std::string& name) const;

  // Adds `job` to `study` (registered before), as pending when the job is new. For a job already
  // stored, its state, attempts and results are kept; its label in this study, spec, plan figures
  // (particles, steps, time_step, estimated_core_hours, when given) and the given factors are
  // updated. The record's `study` field is ignored; `state` and the run fields are not written.
  void upsert_job(const std::string& study, const JobRecord& job);
  // Unlists from `study` every job whose id is not in `ids` (an edited design no longer has it),
  // so that its views, status and report describe the study as it now is. The jobs themselves,
  // their events and samples stay in the database (listed again if the design brings them back).
  // Returns their ids.
  std::vector<std::string> keep_only_study_jobs(const std::string& study,
                                                const std::vector<std::string>& ids);

  // State changes; each logs a job event. mark_running needs a job that is pending, failed or
  // interrupted, counts an attempt and clears the last error; the others need a running job.
  // Anything else is a scheduler bug (kInternal).
  void mark_running(const std::string& id, const std::string& worker);
  void update_progress(const std::string& id, double progress);
  void mark_done(const std::string& id, const JobSummary& summary);
  void mark_failed(const std::string& id, const std::string& error);
  void mark_interrupted(const std::string& id, const std::string& reason = {});
  // A done job back to pending (its series turned out incomplete): the next run reruns it.
  void reopen(const std::string& id, const std::string& reason);
  // Marks every job still `running` as interrupted: after a coordinator died, nobody runs them.
  // Returns how many.
  int interrupt_running_jobs(const std::string& reason);
  void log_event(const std::string& id, const std::string& event, const std::string& detail);

  std::vector<JobRecord> jobs(const std::string& study) const;  // in the order they were added
  std::optional<JobRecord> job(const std::string& id) const;
  std::vector<JobEvent> events(const std::string& id) const;  // oldest first

  // Appends samples; a sample already stored (same job, t, index and region) is an error.
  void record_samples(const std::string& id, const std::vector<Sample>& samples);
  // For a resumed job: deletes its samples with t >= t0 and inserts `samples` (each with
  // t >= t0), in one transaction, so a rerun from t0 leaves no duplicate and no gap.
  void replace_samples_from(const std::string& id, double t0, const std::vector<Sample>& samples);
  std::vector<Sample> samples(const std::string& id) const;  // by t, index, region
  // The distinct sample times of a job before `t_end` [s]: how many, and the last (NaN if none).
  struct SampleTimes {
    std::int64_t count = 0;
    double last = 0.0;
  };
  SampleTimes sample_times_before(const std::string& id, double t_end) const;

  // What the report reads of a study's series. Per job of `study` in study order, with the
  // summary of its `index_name` series in `region` (none without samples there).
  std::vector<StudyJobSummary> series_summaries(const std::string& study,
                                                const std::string& index_name,
                                                const std::string& region) const;
  // Every series of every job of `study`, by the job's place in the study, index and region.
  std::vector<IndexSummaryRow> index_summaries(const std::string& study) const;
  // The `index_name` series in `region` of each job of `study` that has one, in one read.
  std::map<std::string, IndexSeries> series(const std::string& study, const std::string& index_name,
                                            const std::string& region) const;

  // Runs one SQL statement (for `drumix query`; a read-only database refuses any write with
  // SQLite's error). An error is kInput, naming the database file.
  QueryResult query(const std::string& sql);

 private:
  void require_writable() const;
  // The job's state; a job not in the database is a scheduler bug (kInternal).
  JobState state_of(const std::string& id) const;
  void log(const std::string& id, const std::string& event, const std::string& detail);
  void set_state_from_running(const std::string& id, JobState state, const std::string& event,
                              const std::string& detail);
  void insert_samples(const std::string& id, const std::vector<Sample>& samples);

  std::unique_ptr<SqliteConnection> connection_;
  Mode mode_ = Mode::kReadWrite;
  std::int64_t version_at_open_ = 0;  // before any migration
  int transaction_depth_ = 0;         // open Transaction guards
};

}  // namespace store
