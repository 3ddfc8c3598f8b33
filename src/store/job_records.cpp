#include "store/results_database.h"

#include <fmt/format.h>

#include <map>
#include <set>

#include "core/error.h"
#include "store/sqlite_connection.h"

namespace store {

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

JobState ResultsDatabase::state_of(const std::string& id) const {
  Statement statement = connection_->prepare("SELECT state FROM jobs WHERE id = ?1");
  statement.bind(1, id);
  if (!statement.step()) {
    throw drumix::Error(path(), "no job " + id + " in the database",
                        drumix::Error::Kind::kInternal);
  }
  return job_state_from_string(statement.text(0));
}

std::vector<std::string> ResultsDatabase::keep_only_study_jobs(
    const std::string& study, const std::vector<std::string>& ids) {
  const std::set<std::string> keep(ids.begin(), ids.end());
  Transaction transaction(*this);
  std::vector<std::string> unlisted;
  {
    Statement listed =
        connection_->prepare("SELECT job FROM study_jobs WHERE study = ?1 ORDER BY position");
    listed.bind(1, study);
    while (listed.step()) {
      if (!keep.count(listed.text(0))) unlisted.push_back(listed.text(0));
    }
  }
  for (const std::string& id : unlisted) {
    connection_->prepare("DELETE FROM study_jobs WHERE study = ?1 AND job = ?2")
        .bind(1, study)
        .bind(2, id)
        .run();
  }
  transaction.commit();
  return unlisted;
}

void ResultsDatabase::upsert_job(const std::string& study, const JobRecord& job) {
  if (job.id.empty()) {
    throw drumix::Error(path(), "a job needs an id", drumix::Error::Kind::kInternal);
  }
  Transaction transaction(*this);
  if (!this->study(study)) {
    throw drumix::Error(path(), "study " + study + " is not registered",
                        drumix::Error::Kind::kInternal);
  }
  connection_
      ->prepare(std::string("INSERT INTO jobs (id, spec_json, particles, steps, time_step, "
                            "estimated_core_hours, sample_times, created_at, updated_at) VALUES "
                            "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ") +
                kSqlNow + ", " + kSqlNow +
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
  connection_
      ->prepare(
          "INSERT INTO study_jobs (study, job, label, position) VALUES (?1, ?2, ?3, (SELECT "
          "COALESCE(MAX(position), 0) + 1 FROM study_jobs WHERE study = ?1)) ON CONFLICT "
          "(study, job) DO UPDATE SET label = excluded.label")
      .bind(1, study)
      .bind(2, job.id)
      .bind(3, job.label)
      .run();
  for (const JobFactor& factor : job.factors) {
    connection_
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
  std::map<std::string, std::size_t> place;  // job id -> index into out
  {
    Statement statement =
        connection_->prepare(std::string("SELECT ") + kJobColumns +
                             " FROM study_jobs sj JOIN jobs j ON j.id = sj.job WHERE sj.study = "
                             "?1 ORDER BY sj.position");
    statement.bind(1, study);
    while (statement.step()) {
      out.push_back(read_job(statement));
      place[out.back().id] = out.size() - 1;
    }
  }
  // Every job's factors in one read: the study's in design order, then any a job has from other
  // studies.
  Statement statement = connection_->prepare(
      "SELECT f.job, f.factor, f.value_text, f.value_num FROM study_jobs sj JOIN job_factors f ON "
      "f.job = sj.job LEFT JOIN study_factors sf ON sf.study = sj.study AND sf.factor = f.factor "
      "WHERE sj.study = ?1 ORDER BY sj.position, sf.position IS NULL, sf.position, f.factor");
  statement.bind(1, study);
  while (statement.step()) {
    out[place.at(statement.text(0))].factors.push_back(
        JobFactor{statement.text(1), statement.text(2), statement.optional_real(3)});
  }
  return out;
}

std::optional<JobRecord> ResultsDatabase::job(const std::string& id) const {
  std::optional<JobRecord> job;
  {
    Statement statement = connection_->prepare(
        std::string("SELECT ") + kJobColumns +
        " FROM jobs j LEFT JOIN study_jobs sj ON sj.job = j.id WHERE j.id = ?1 "
        "ORDER BY sj.study LIMIT 1");
    statement.bind(1, id);
    if (!statement.step()) return std::nullopt;
    job = read_job(statement);
  }
  Statement statement = connection_->prepare(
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

}  // namespace store
