#include "store/results_database.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/shortest_decimal.h"
#include "store/sqlite_connection.h"

namespace store {

void ResultsDatabase::insert_samples(const std::string& id, const std::vector<Sample>& samples) {
  state_of(id);  // a clear "no job" instead of a foreign-key failure
  Statement statement = connection_->prepare(
      "INSERT INTO samples (job, t, index_name, region, value) VALUES (?1, ?2, ?3, ?4, ?5)");
  for (const Sample& sample : samples) {
    // SQLite stores NaN as NULL: say which sample instead of "NOT NULL constraint failed".
    if (!std::isfinite(sample.t) || !std::isfinite(sample.value)) {
      throw drumix::Error(path(),
                          "job " + id + ": the " + sample.index_name + " sample of " +
                              sample.region + " at t = " + drumix::shortest_decimal(sample.t) +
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

void ResultsDatabase::record_samples(const std::string& id, const std::vector<Sample>& samples) {
  Transaction transaction(*this);
  insert_samples(id, samples);
  transaction.commit();
}

void ResultsDatabase::replace_samples_from(const std::string& id, double t0,
                                           const std::vector<Sample>& samples) {
  for (const Sample& sample : samples) {
    if (!(sample.t >= t0)) {
      throw drumix::Error(path(),
                          "a replacement sample at t = " + drumix::shortest_decimal(sample.t) +
                              " s lies before the resume time " + drumix::shortest_decimal(t0) +
                              " s",
                          drumix::Error::Kind::kInternal);
    }
  }
  Transaction transaction(*this);
  state_of(id);
  connection_->prepare("DELETE FROM samples WHERE job = ?1 AND t >= ?2")
      .bind(1, id)
      .bind(2, t0)
      .run();
  const int removed = connection_->changes();
  insert_samples(id, samples);
  log(id, "samples_replaced",
      "from t = " + drumix::shortest_decimal(t0) + " s: " + std::to_string(removed) + " removed, " +
          std::to_string(samples.size()) + " written");
  transaction.commit();
}

ResultsDatabase::SampleTimes ResultsDatabase::sample_times_before(const std::string& id,
                                                                  double t_end) const {
  Statement statement = connection_->prepare(
      "SELECT COUNT(DISTINCT t), MAX(t) FROM samples WHERE job = ?1 AND t < ?2");
  statement.bind(1, id).bind(2, t_end);
  SampleTimes times;
  if (statement.step()) {
    times.count = statement.integer(0);
    times.last = statement.optional_real(1).value_or(std::numeric_limits<double>::quiet_NaN());
  }
  return times;
}

std::vector<Sample> ResultsDatabase::samples(const std::string& id) const {
  Statement statement = connection_->prepare(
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

namespace {

// The columns samples, mean_value, final_value, max_value, t90 of index_summary from `first` on.
SeriesSummary read_summary(const Statement& statement, int first) {
  return SeriesSummary{statement.integer(first), statement.real(first + 1),
                       statement.real(first + 2), statement.real(first + 3),
                       statement.optional_real(first + 4)};
}

}  // namespace

std::vector<StudyJobSummary> ResultsDatabase::series_summaries(const std::string& study,
                                                               const std::string& index_name,
                                                               const std::string& region) const {
  Statement statement = connection_->prepare(
      "SELECT sj.job, sj.label, s.samples, s.mean_value, s.final_value, s.max_value, s.t90 FROM "
      "study_jobs sj LEFT JOIN index_summary s ON s.job = sj.job AND s.index_name = ?2 AND "
      "s.region = ?3 WHERE sj.study = ?1 ORDER BY sj.position");
  statement.bind(1, study).bind(2, index_name).bind(3, region);
  std::vector<StudyJobSummary> out;
  while (statement.step()) {
    StudyJobSummary job{statement.text(0), statement.text(1), std::nullopt};
    if (!statement.is_null(3)) job.summary = read_summary(statement, 2);
    out.push_back(std::move(job));
  }
  return out;
}

std::vector<IndexSummaryRow> ResultsDatabase::index_summaries(const std::string& study) const {
  Statement statement = connection_->prepare(
      "SELECT label, job, index_name, region, samples, mean_value, final_value, max_value, t90 "
      "FROM study_index_summary WHERE study = ?1 ORDER BY position, index_name, region");
  statement.bind(1, study);
  std::vector<IndexSummaryRow> out;
  while (statement.step()) {
    out.push_back({statement.text(0), statement.text(1), statement.text(2), statement.text(3),
                   read_summary(statement, 4)});
  }
  return out;
}

std::map<std::string, IndexSeries> ResultsDatabase::series(const std::string& study,
                                                           const std::string& index_name,
                                                           const std::string& region) const {
  Statement statement = connection_->prepare(
      "SELECT s.job, s.t, s.value FROM samples s JOIN study_jobs sj ON sj.job = s.job WHERE "
      "sj.study = ?1 AND s.index_name = ?2 AND s.region = ?3 ORDER BY s.job, s.t");
  statement.bind(1, study).bind(2, index_name).bind(3, region);
  std::map<std::string, IndexSeries> out;
  while (statement.step()) {
    out[statement.text(0)].emplace_back(statement.real(1), statement.real(2));
  }
  return out;
}

}  // namespace store
