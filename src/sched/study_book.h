#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sched/protocol.h"
#include "sched/study_lock.h"
#include "store/results_database.h"
#include "study/study_spec.h"

namespace sched {

// The coordinator's side of a study run, whatever runs the jobs (worker processes, MPI ranks): the
// one writer of the results database. It takes the workers' protocol lines (sched/worker.h),
// writes each sample time in one transaction, records starts, completions, failures, resumes and
// interruptions, decides retries, and reports progress on stderr.
class StudyBook {
 public:
  // Locks the study's results folder and the database file itself for this coordinator first: a
  // second `drumix run` on the same study, or on the same database reached by any path, fails
  // here, before it touches anything (sched/study_lock.h).
  StudyBook(const study::Study& study, const std::string& database, int retries);

  // The locks' descriptors, which a forked worker closes.
  std::vector<int> lock_fds() const;

  // Registers the study and its jobs, marks jobs a dead coordinator left running as interrupted,
  // and returns the jobs to run (not done), largest estimated cost first so that the long jobs
  // do not end up last on an otherwise idle machine.
  std::vector<const study::StudyJob*> open(std::size_t workers);

  // Before a job's worker starts: a checkpoint the database disagrees with is discarded (below),
  // and the job's folder gets its job.json.
  void starting(const study::StudyJob& job);
  // Its worker has started, on `worker` ("local pid 4711").
  void started(const study::StudyJob& job, const std::string& worker);
  // Protocol text (whole lines or parts of them, sched/protocol.h) from the job's worker.
  // Returns false once the worker said something malformed: the job has failed, and whatever
  // the worker says from then on is ignored (the coordinator abandons it).
  bool output(const study::StudyJob& job, const std::string& text);
  // The worker ended with `status` (0 done, 3 failed, 4 stopped; a signal as 128 + signal) or
  // `failure` (its description when the worker died). Returns true when the job is to be retried.
  bool finished(const study::StudyJob& job, int status, const std::string& failure = {});
  // A job ran out of disk space (its message, else empty): the executors start no other job,
  // stop the running ones at a checkpoint and exit 1; the same command resumes after space is
  // freed. Such a job is marked interrupted, not failed, and spends no retry.
  const std::string& disk_full() const { return disk_full_; }
  // The coordinator's own write failed for lack of space (`message`, e.g. SQLite's "database or
  // disk is full"): from now on disk_full() says so, naming the database, and the executors
  // stop as for a job's full disk. Rolled back whole, like every failed write: nothing is lost.
  void storage_full(const std::string& message);
  // The job's worker was stopped from outside while the study ran on (sched/worker_exit.h: a
  // SIGTERM sent to the worker alone, a preemption): marked interrupted, it spends no attempt,
  // and true says to queue it again, to resume from its checkpoint. False once a job has been
  // stopped so kMaxOutsideStops times in one run; it then counts as failed (finished()).
  bool requeue_stopped(const study::StudyJob& job, const std::string& how);
  static constexpr int kMaxOutsideStops = 10;
  // The job was stopped by a signal; it resumes from its checkpoint next time.
  void interrupted(const study::StudyJob& job, const std::string& reason);

  // The coordinator gave a running job `threads` engine threads instead of `before`: logged, and
  // recorded in job_events as "threads".
  void threads_granted(const study::StudyJob& job, int threads, int before,
                       const std::string& where);
  // The share of a running job still to simulate, from its last progress line (1 before any).
  double fraction_left(const study::StudyJob& job) const;

  void print_status(std::size_t queued) const;
  void summary() const;
  void log(const std::string& line) const;
  // 0 when every job is done, 1 when some failed for good.
  int exit_code() const { return failed_ > 0 || !disk_full_.empty() ? 1 : 0; }

 private:
  struct Live {
    std::string buffer;
    std::vector<store::Sample> pending;
    std::string error;
    bool done = false;
    store::JobSummary summary;
    double time = 0.0;
    double end_time = 0.0;
    double rate = 0.0;
    double checkpoint_seconds = 0.0;
    bool broken = false;  // a malformed line came: the job failed
    std::chrono::steady_clock::time_point started;
  };
  static constexpr std::size_t kMaxLineLength = 1 << 20;
  // Before a job starts: a checkpoint that does not agree with the samples the database holds
  // (a database deleted, emptied or swapped while checkpoints survived) is discarded, with the
  // reason in job_events, so the job restarts from t = 0 instead of leaving a gap.
  void check_checkpoint(const study::StudyJob& job);
  void handle(const study::StudyJob& job, Live& live, const protocol::Message& message);
  void flush(const study::StudyJob& job, Live& live);

  const study::Study& study_;
  std::string disk_full_;
  std::vector<std::unique_ptr<StudyLock>> locks_;  // before the database: taken before it opens
  store::ResultsDatabase database_;
  int retries_;
  std::map<std::string, Live> live_;
  std::map<std::string, int> attempts_;
  std::map<std::string, int> outside_stops_;  // requeue_stopped() calls per job
  std::size_t total_ = 0;
  std::size_t done_ = 0;
  std::size_t failed_ = 0;
};

}  // namespace sched
