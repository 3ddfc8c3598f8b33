#include "sched/study_book.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>

#include "core/error.h"
#include "core/safe_file.h"
#include "sched/job_checkpoint.h"
#include "sched/study_database.h"
#include "store/checkpoint_file.h"

namespace sched {

using Clock = std::chrono::steady_clock;

namespace {

std::vector<std::unique_ptr<StudyLock>> lock_study(const study::Study& study,
                                                   const std::string& database) {
  namespace fs = std::filesystem;
  std::vector<std::unique_ptr<StudyLock>> locks;
  const std::string folder = study.results_folder();
  fs::create_directories(folder);
  locks.push_back(
      std::make_unique<StudyLock>(folder + "/.drumix-run.lock",
                                  fmt::format("study {}'s results folder {}", study.name, folder)));
  // The database file itself, however it is reached: a runner started elsewhere with --db, or
  // through a link, meets the same lock.
  const std::string file = database.empty() ? folder + "/study.sqlite" : database;
  locks.push_back(std::make_unique<StudyLock>(file, "the results database " + file,
                                              StudyLock::Holder::kNotWritten));
  return locks;
}

}  // namespace

StudyBook::StudyBook(const study::Study& study, const std::string& database, int retries)
    : study_(study),
      locks_(lock_study(study, database)),
      database_(database_path(study, database)),
      retries_(retries) {}

std::vector<int> StudyBook::lock_fds() const {
  std::vector<int> fds;
  for (const auto& lock : locks_) {
    if (lock->held()) fds.push_back(lock->fd());
  }
  return fds;
}

void StudyBook::log(const std::string& line) const { std::cerr << "drumix: " << line << std::endl; }

std::vector<const study::StudyJob*> StudyBook::open(std::size_t workers) {
  const std::vector<std::string> unlisted = register_study(database_, study_);
  if (!unlisted.empty()) {
    log(
        fmt::format("{} job(s) of an earlier version of study {} are no longer in its design: "
                    "kept in the database with their results, but not listed under the study",
                    unlisted.size(), study_.name));
  }
  const int orphans = database_.interrupt_running_jobs("the coordinator stopped while it ran");
  if (orphans > 0) {
    log(fmt::format("{} job(s) left running by an earlier run: resuming them", orphans));
  }
  std::map<std::string, const study::StudyJob*> by_id;
  for (const auto& job : study_.jobs) by_id[job.id()] = &job;
  std::vector<const study::StudyJob*> queue;
  for (const auto& record : database_.jobs(study_.name)) {
    if (!by_id.count(record.id)) continue;  // a job of another version of the study
    if (record.incomplete_series()) {
      // Samples went missing after the job ran (a database restored from a backup, a row
      // deleted by hand): run it again rather than report a short series.
      const std::string reason =
          fmt::format("done, but the database holds {}: run again", record.series_shortfall());
      store::ResultsDatabase::Transaction transaction(database_);
      database_.reopen(record.id, reason);
      transaction.commit();
      log(fmt::format("{} ({}): {}", by_id[record.id]->expanded.label, record.id, reason));
      queue.push_back(by_id[record.id]);
    } else if (record.state == store::JobState::kDone) {
      ++done_;
    } else {
      queue.push_back(by_id[record.id]);
    }
  }
  std::stable_sort(queue.begin(), queue.end(), [](const auto* a, const auto* b) {
    return a->estimated_core_hours > b->estimated_core_hours;
  });
  total_ = done_ + queue.size();
  log(fmt::format("study {}: {} jobs, {} done, {} to run, {} at a time", study_.name, total_, done_,
                  queue.size(), workers));
  return queue;
}

void StudyBook::check_checkpoint(const study::StudyJob& job) {
  const std::filesystem::path folder = job_folder(study_, job);
  if (!std::filesystem::exists(folder)) return;
  const auto resume = find_resume_cursor(job, folder);
  if (!resume) return;  // the worker starts afresh and reports why
  // Resuming at sample number n keeps the database's samples before its time and rewrites the
  // rest: the database must hold exactly those n sample times, 0, every, ..., (n - 1) every.
  const std::uint64_t next = resume->next_sample;
  const double t = resume->resume_sample_time(job.job);
  const auto held = database_.sample_times_before(job.id(), t);
  const double last = static_cast<double>(next) * job.job.sampling.every - job.job.sampling.every;
  const bool agree =
      held.count == static_cast<std::int64_t>(next) &&
      (next == 0 || std::abs(held.last - last) <= 1e-9 * std::max(1.0, std::abs(last)));
  if (agree) return;
  const std::string detail = fmt::format(
      "its checkpoint resumes at t = {} s after {} sample times, but the database holds {} "
      "before that{}: the checkpoint is discarded and the job restarts from t = 0",
      t, next, held.count,
      held.count > 0 ? fmt::format(" (the last at t = {} s)", held.last) : std::string());
  store::remove_checkpoints(folder);
  store::ResultsDatabase::Transaction transaction(database_);
  database_.log_event(job.id(), "checkpoint_discarded", detail);
  transaction.commit();
  log(fmt::format("{} ({}): {}", job.expanded.label, job.id(), detail));
}

namespace {

// job.json in the job's folder: what the hash-named folder holds, for a reader who opens it in a
// file browser or ParaView. Blocks and replicates are numbered from 1, as the report's
// block_N_* files and the case labels number them.
std::string job_description(const study::Study& study, const study::StudyJob& job) {
  nlohmann::ordered_json cases = nlohmann::ordered_json::array();
  const auto& e = job.expanded;
  for (std::size_t k = 0; k < e.labels.size(); ++k) {
    const std::size_t block = e.blocks[k];
    cases.push_back({{"label", e.labels[k]},
                     {"case", e.case_labels[k]},
                     {"block", block < study.blocks.size() ? study.blocks[block].label : ""},
                     {"block_number", block + 1},
                     {"replicate", e.replicates[k] + 1}});
  }
  nlohmann::ordered_json factors = nlohmann::ordered_json::object();
  for (const auto& [path, value] : e.factors) factors[path] = value;
  const nlohmann::ordered_json description = {
      {"study", study.name}, {"study_file", study.file}, {"id", job.id()}, {"label", e.label},
      {"cases", cases},      {"factors", factors},       {"spec", e.spec}};
  return description.dump(2) + "\n";
}

}  // namespace

void StudyBook::starting(const study::StudyJob& job) {
  check_checkpoint(job);
  const std::filesystem::path folder = job_folder(study_, job);
  std::filesystem::create_directories(folder);
  drumix::replace_file(folder / "job.json", job_description(study_, job));
}

void StudyBook::started(const study::StudyJob& job, const std::string& worker) {
  store::ResultsDatabase::Transaction transaction(database_);
  database_.mark_running(job.id(), worker);
  transaction.commit();
  Live live;
  live.end_time = job.job.end_time();
  live.started = Clock::now();
  live_[job.id()] = live;
  log(fmt::format("started {} ({}) on {}", job.expanded.label, job.id(), worker));
}

void StudyBook::flush(const study::StudyJob& job, Live& live) {
  if (live.pending.empty()) return;
  store::ResultsDatabase::Transaction transaction(database_);
  database_.record_samples(job.id(), live.pending);
  database_.update_progress(job.id(), std::min(1.0, live.time / std::max(live.end_time, 1e-300)));
  transaction.commit();
  live.pending.clear();
}

bool StudyBook::output(const study::StudyJob& job, const std::string& text) {
  Live& live = live_[job.id()];
  if (live.broken) return false;
  live.buffer += text;
  std::size_t start = 0;
  for (std::size_t end; (end = live.buffer.find('\n', start)) != std::string::npos;
       start = end + 1) {
    const std::string_view line(live.buffer.data() + start, end - start);
    try {
      handle(job, live, protocol::parse(line));
    } catch (const drumix::Error& e) {
      if (e.kind() != drumix::Error::Kind::kInternal) throw;  // the database's, not the worker's
      // A worker that says something malformed cannot be trusted with the rest of its series:
      // the job fails (and is retried from a checkpoint that agrees with the database).
      live.broken = true;
      live.done = false;
      live.pending.clear();
      live.error = e.what();
      live.buffer.clear();
      log(fmt::format("{} ({}): {}", job.expanded.label, job.id(), e.what()));
      return false;
    }
  }
  live.buffer.erase(0, start);
  // A line longer than any the protocol writes is a worker gone wrong, not a line still coming.
  if (live.buffer.size() > kMaxLineLength) {
    live.broken = true;
    live.done = false;
    live.error = fmt::format("worker protocol: a line of more than {} characters", kMaxLineLength);
    live.buffer.clear();
    return false;
  }
  return true;
}

void StudyBook::handle(const study::StudyJob& job, Live& live, const protocol::Message& message) {
  namespace p = protocol;
  if (const auto* s = std::get_if<p::Sample>(&message)) {
    live.pending.push_back({s->t, s->index, s->region, s->value});
  } else if (std::holds_alternative<p::SampleTimeDone>(message)) {
    // The sample time is complete: written in one transaction, so the database never holds part
    // of one.
    flush(job, live);
  } else if (const auto* progress = std::get_if<p::Progress>(&message)) {
    live.time = progress->time;
    live.end_time = progress->end_time;
    live.rate = progress->particle_steps_per_second;
  } else if (const auto* done = std::get_if<p::Done>(&message)) {
    live.summary.particles = static_cast<std::int64_t>(done->particles);
    live.summary.steps = static_cast<std::int64_t>(done->steps);
    live.summary.time_step = done->time_step;
    live.summary.wall_seconds = done->wall_seconds;
    live.done = true;
  } else if (const auto* failed = std::get_if<p::Failed>(&message)) {
    live.error = failed->message;
  } else if (const auto* resumed = std::get_if<p::Resumed>(&message)) {
    // The worker's samples start here (0, or where its checkpoint left off): what the database
    // holds from there on is replaced.
    const double t = resumed->t;
    store::ResultsDatabase::Transaction transaction(database_);
    database_.replace_samples_from(job.id(), t, {});
    if (t > 0.0) {
      database_.log_event(job.id(), "resumed", fmt::format("from its checkpoint, t = {} s", t));
    }
    transaction.commit();
    if (t > 0.0)
      log(fmt::format("resumed {} from its checkpoint at t = {} s", job.expanded.label, t));
  } else if (const auto* remark = std::get_if<p::Remark>(&message)) {
    store::ResultsDatabase::Transaction transaction(database_);
    database_.log_event(job.id(), remark->event, remark->text);
    transaction.commit();
    log(fmt::format("{}: {}", job.expanded.label, remark->text));
  } else if (const auto* checkpointed = std::get_if<p::Checkpointed>(&message)) {
    live.checkpoint_seconds += checkpointed->seconds;
  }
}

void StudyBook::threads_granted(const study::StudyJob& job, int threads, int before,
                                const std::string& where) {
  const std::string detail =
      fmt::format("{} engine threads instead of {}{}, as no job waits", threads, before, where);
  store::ResultsDatabase::Transaction transaction(database_);
  database_.log_event(job.id(), "threads", detail);
  transaction.commit();
  log(fmt::format("{} ({}): {}", job.expanded.label, job.id(), detail));
}

void StudyBook::storage_full(const std::string& message) {
  if (!disk_full_.empty()) return;
  disk_full_ = message.find("no space left on device while writing") != std::string::npos
                   ? message
                   : drumix::write_failure(ENOSPC, database_.path());
}

double StudyBook::fraction_left(const study::StudyJob& job) const {
  const auto found = live_.find(job.id());
  if (found == live_.end() || found->second.end_time <= 0.0) return 1.0;
  return std::clamp(1.0 - found->second.time / found->second.end_time, 0.0, 1.0);
}

bool StudyBook::finished(const study::StudyJob& job, int status, const std::string& failure) {
  Live& live = live_[job.id()];
  const std::string id = job.id();
  if (live.done && status == 0) {
    flush(job, live);
    // Done means a whole series: anything short (the database changed under the run) is a
    // failure, rerun from t = 0.
    const auto held = database_.sample_times_before(id, std::numeric_limits<double>::infinity());
    const auto expected = static_cast<std::int64_t>(job.job.sample_times());
    if (held.count != expected) {
      live.done = false;
      live.error = fmt::format(
          "the run ended with {} of its {} sample times in the database: rerunning it from t = 0",
          held.count, expected);
      store::remove_checkpoints(job_folder(study_, job));
    }
  }
  if (live.done && status == 0) {
    store::ResultsDatabase::Transaction transaction(database_);
    database_.mark_done(id, live.summary);
    transaction.commit();
    ++done_;
    const double rate = live.summary.wall_seconds > 0
                            ? static_cast<double>(live.summary.particles) *
                                  static_cast<double>(live.summary.steps) /
                                  live.summary.wall_seconds
                            : 0.0;
    log(
        fmt::format("done {} ({}) in {:.1f} s, {:.3g} particle-steps/s, checkpoints {:.2f} s "
                    "[{}/{}]",
                    job.expanded.label, id, live.summary.wall_seconds, rate,
                    live.checkpoint_seconds, done_, total_));
    live_.erase(id);
    return false;
  }
  std::string error = live.error.empty() ? failure : live.error;
  if (error.empty()) error = fmt::format("the worker ended with status {}", status);
  if (drumix::is_disk_full(error)) {
    // Not the job's fault and no attempt spent: the study stops, and once there is room again
    // the same command resumes the job from its last checkpoint.
    store::ResultsDatabase::Transaction transaction(database_);
    database_.mark_interrupted(id, error);
    transaction.commit();
    live_.erase(id);
    if (disk_full_.empty()) disk_full_ = error;
    log(fmt::format("stopped {} ({}): {}", job.expanded.label, id, error));
    return false;
  }
  {
    // Samples of an unfinished sample time are dropped: the retry writes them again.
    store::ResultsDatabase::Transaction transaction(database_);
    database_.mark_failed(id, error);
    transaction.commit();
  }
  live_.erase(id);
  if (++attempts_[id] <= retries_) {
    log(fmt::format("failed {} ({}): {}; retrying", job.expanded.label, id, error));
    return true;
  }
  ++failed_;
  log(fmt::format("failed {} ({}): {}", job.expanded.label, id, error));
  return false;
}

bool StudyBook::requeue_stopped(const study::StudyJob& job, const std::string& how) {
  if (++outside_stops_[job.id()] > kMaxOutsideStops) return false;
  interrupted(job, how + " (stopped from outside)");
  log(fmt::format("stopped {} ({}): {}; no attempt spent, resuming it from its checkpoint",
                  job.expanded.label, job.id(), how));
  return true;
}

void StudyBook::interrupted(const study::StudyJob& job, const std::string& reason) {
  store::ResultsDatabase::Transaction transaction(database_);
  database_.mark_interrupted(job.id(), reason);
  transaction.commit();
  live_.erase(job.id());
}

void StudyBook::print_status(std::size_t queued) const {
  for (const auto& job : study_.jobs) {
    const auto it = live_.find(job.id());
    if (it == live_.end()) continue;
    const Live& r = it->second;
    const double elapsed = std::chrono::duration<double>(Clock::now() - r.started).count();
    const double eta = r.time > 0 ? elapsed * (r.end_time - r.time) / r.time : 0.0;
    log(fmt::format("  {:<28} t = {:7.2f} / {:.2f} s  {:9.3g} particle-steps/s  ETA {:.0f} s",
                    job.expanded.label, r.time, r.end_time, r.rate, eta));
  }
  log(fmt::format("study {}: {}/{} done, {} running, {} queued", study_.name, done_, total_,
                  live_.size(), queued));
}

void StudyBook::summary() const {
  log(fmt::format("study {}: {} of {} jobs done, {} failed", study_.name, done_, total_, failed_));
}

}  // namespace sched
