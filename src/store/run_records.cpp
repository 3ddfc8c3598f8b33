#include "store/results_database.h"

#include "core/error.h"
#include "core/shortest_decimal.h"
#include "store/sqlite_connection.h"

namespace store {

void ResultsDatabase::log(const std::string& id, const std::string& event,
                          const std::string& detail) {
  Statement statement =
      connection_->prepare(std::string("INSERT INTO job_events (job, at, event, detail) "
                                       "VALUES (?1, ") +
                           kSqlNow + ", ?2, ?3)");
  statement.bind(1, id).bind(2, event).bind(3, detail).run();
}

void ResultsDatabase::set_state_from_running(const std::string& id, JobState state,
                                             const std::string& event, const std::string& detail) {
  const JobState current = state_of(id);
  if (current != JobState::kRunning) {
    throw drumix::Error(path(),
                        "job " + id + " is " + std::string(to_string(current)) +
                            ", not running: it cannot become " + std::string(to_string(state)),
                        drumix::Error::Kind::kInternal);
  }
  Statement statement = connection_->prepare(
      std::string("UPDATE jobs SET state = ?2, updated_at = ") + kSqlNow +
      ", finished_at = CASE WHEN ?2 = 'interrupted' THEN NULL ELSE " + kSqlNow +
      " END, error = CASE WHEN ?2 = 'failed' THEN ?3 ELSE error END WHERE id = ?1");
  statement.bind(1, id).bind(2, to_string(state)).bind(3, detail).run();
  log(id, event, detail);
}

void ResultsDatabase::mark_running(const std::string& id, const std::string& worker) {
  Transaction transaction(*this);
  const JobState current = state_of(id);
  if (current == JobState::kRunning || current == JobState::kDone) {
    throw drumix::Error(
        path(),
        "job " + id + " is " + std::string(to_string(current)) + " and cannot be started again",
        drumix::Error::Kind::kInternal);
  }
  connection_
      ->prepare(std::string("UPDATE jobs SET state = 'running', attempts = attempts + 1, worker "
                            "= ?2, started_at = ") +
                kSqlNow + ", finished_at = NULL, error = NULL, progress = 0, updated_at = " +
                kSqlNow + " WHERE id = ?1")
      .bind(1, id)
      .bind(2, worker)
      .run();
  Statement attempts = connection_->prepare("SELECT attempts FROM jobs WHERE id = ?1");
  attempts.bind(1, id).step();
  log(id, "started", "attempt " + std::to_string(attempts.integer(0)) + " on " + worker);
  transaction.commit();
}

void ResultsDatabase::update_progress(const std::string& id, double progress) {
  if (!(progress >= 0.0 && progress <= 1.0)) {
    throw drumix::Error(path(),
                        "job progress " + drumix::shortest_decimal(progress) + " is outside 0-1",
                        drumix::Error::Kind::kInternal);
  }
  Transaction transaction(*this);
  if (state_of(id) != JobState::kRunning) {
    throw drumix::Error(path(), "job " + id + " is not running", drumix::Error::Kind::kInternal);
  }
  connection_
      ->prepare(std::string("UPDATE jobs SET progress = ?2, updated_at = ") + kSqlNow +
                " WHERE id = ?1")
      .bind(1, id)
      .bind(2, progress)
      .run();
  transaction.commit();
}

void ResultsDatabase::mark_done(const std::string& id, const JobSummary& summary) {
  Transaction transaction(*this);
  set_state_from_running(id, JobState::kDone, "done",
                         "wall " + drumix::shortest_decimal(summary.wall_seconds) + " s");
  connection_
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
  connection_
      ->prepare(
          "UPDATE jobs SET sample_rows = (SELECT COUNT(*) FROM samples WHERE job = ?1) WHERE id = "
          "?1")
      .bind(1, id)
      .run();
  transaction.commit();
}

void ResultsDatabase::mark_failed(const std::string& id, const std::string& error) {
  Transaction transaction(*this);
  set_state_from_running(id, JobState::kFailed, "failed", error);
  transaction.commit();
}

void ResultsDatabase::mark_interrupted(const std::string& id, const std::string& reason) {
  Transaction transaction(*this);
  set_state_from_running(id, JobState::kInterrupted, "interrupted", reason);
  transaction.commit();
}

void ResultsDatabase::reopen(const std::string& id, const std::string& reason) {
  Transaction transaction(*this);
  const JobState current = state_of(id);
  if (current != JobState::kDone) {
    throw drumix::Error(path(),
                        "job " + id + " is " + std::string(to_string(current)) +
                            ", not done, and cannot be reopened",
                        drumix::Error::Kind::kInternal);
  }
  connection_
      ->prepare(std::string("UPDATE jobs SET state = 'pending', progress = 0, updated_at = ") +
                kSqlNow + " WHERE id = ?1")
      .bind(1, id)
      .run();
  log(id, "reopened", reason);
  transaction.commit();
}

int ResultsDatabase::interrupt_running_jobs(const std::string& reason) {
  Transaction transaction(*this);
  std::vector<std::string> ids;
  {
    Statement statement = connection_->prepare("SELECT id FROM jobs WHERE state = 'running'");
    while (statement.step()) ids.push_back(statement.text(0));
  }
  for (const auto& id : ids) {
    set_state_from_running(id, JobState::kInterrupted, "interrupted", reason);
  }
  transaction.commit();
  return static_cast<int>(ids.size());
}

void ResultsDatabase::log_event(const std::string& id, const std::string& event,
                                const std::string& detail) {
  Transaction transaction(*this);
  state_of(id);
  log(id, event, detail);
  transaction.commit();
}

std::vector<JobEvent> ResultsDatabase::events(const std::string& id) const {
  Statement statement =
      connection_->prepare("SELECT at, event, detail FROM job_events WHERE job = ?1 ORDER BY seq");
  statement.bind(1, id);
  std::vector<JobEvent> out;
  while (statement.step()) {
    out.push_back(JobEvent{statement.text(0), statement.text(1), statement.text(2)});
  }
  return out;
}

}  // namespace store
