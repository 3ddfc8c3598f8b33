#include "sched/coordinator.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <deque>
#include <map>

#include "core/error.h"
#include "core/safe_file.h"
#include "sched/stop_signal.h"
#include "sched/study_book.h"
#include "study/core_sharing.h"
#include "study/makespan.h"

namespace sched {

namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  const study::StudyJob* job = nullptr;
  std::size_t pool = 0;
  int threads = 1;
  bool abandoned = false;  // told to end: its output broke the protocol
};

class Coordinator {
 public:
  Coordinator(const study::Study& study, const RunOptions& options, Launcher& launcher)
      : options_(options), launcher_(launcher), book_(study, options.database, options.retries) {}

  int run() {
    install_stop_handlers();
    std::size_t slots = 0;
    for (const CorePool& pool : launcher_.pools()) slots += static_cast<std::size_t>(pool.slots);
    const auto queue =
        book_.open(options_.jobs > 0 ? static_cast<std::size_t>(options_.jobs) : slots);
    queue_.assign(queue.begin(), queue.end());

    const bool tty = ::isatty(STDERR_FILENO) != 0;
    Clock::time_point last_status = Clock::now();
    while (!queue_.empty() || !running_.empty()) {
      if (stop_signal() != 0 || !book_.disk_full().empty()) return stop();
      try {
        start_what_fits();
        if (running_.empty()) return no_worker_left();
        if (running_changed_) share_cores();
        for (const LauncherEvent& event : launcher_.wait(std::chrono::milliseconds(500))) {
          if (event.ended) {
            ended(event);
          } else {
            output(event);
          }
        }
      } catch (const drumix::Error& e) {
        // The database's disk filled up (the coordinator's write, not a job's): every job stops
        // at a checkpoint, as for a job's full disk, instead of dying with us.
        if (!drumix::is_disk_full(e)) throw;
        book_.storage_full(e.what());
        return stop();
      }
      if (Clock::now() - last_status > std::chrono::seconds(tty ? 2 : 30)) {
        last_status = Clock::now();
        book_.print_status(queue_.size());
      }
    }
    launcher_.finish();
    book_.summary();
    return book_.exit_code();
  }

 private:
  bool fixed_threads() const { return options_.threads_per_job > 0; }

  int threads_in_use(std::size_t pool) const {
    int in_use = 0;
    for (const auto& [id, r] : running_) in_use += r.pool == pool ? r.threads : 0;
    return in_use;
  }
  std::size_t jobs_in(std::size_t pool) const {
    std::size_t count = 0;
    for (const auto& [id, r] : running_) count += r.pool == pool ? 1 : 0;
    return count;
  }

  // Starts queued jobs while a pool has a free slot (and, unless --jobs or --threads-per-job
  // say otherwise, a free core: jobs given several threads are not joined by more), each in the
  // pool with the most free cores.
  void start_what_fits() {
    while (!queue_.empty()) {
      if (options_.jobs > 0 && running_.size() >= static_cast<std::size_t>(options_.jobs)) return;
      const std::vector<CorePool> pools = launcher_.pools();
      std::size_t best = pools.size();
      int best_free = -1;
      for (std::size_t p = 0; p < pools.size(); ++p) {
        if (pools[p].slots <= 0) continue;
        const int free = pools[p].cores - threads_in_use(p);
        const bool may_start = options_.jobs > 0 || fixed_threads() || jobs_in(p) == 0 || free > 0;
        if (may_start && free > best_free) {
          best = p;
          best_free = free;
        }
      }
      if (best == pools.size()) return;
      std::size_t slots = static_cast<std::size_t>(pools[best].slots);
      if (options_.jobs > 0) {
        slots = std::min(slots, static_cast<std::size_t>(options_.jobs) - running_.size());
      }
      const study::StudyJob* job = queue_.front();
      int threads = fixed_threads() ? options_.threads_per_job
                                    : study::threads_for_starting_job(
                                          std::max(0, best_free), std::min(queue_.size(), slots));
      if (!fixed_threads() && !launcher_.resizes_running_jobs()) {
        // It keeps them to its end: no more than its size pays for, the rest for other jobs.
        const auto& counts = job->job.bed.counts;
        threads = study::default_thread_count(static_cast<double>(counts[0] + counts[1]), threads);
      }
      book_.starting(*job);  // first: it may discard a checkpoint the worker would resume from
      const WorkerId worker = launcher_.start(*job, best, threads);
      queue_.pop_front();
      running_[worker] = Running{job, best, threads};
      running_changed_ = true;
      book_.started(*job, launcher_.where(worker));
    }
  }

  // Once no job waits, each pool's cores go to the jobs it runs (study/core_sharing.h). Done when
  // the set of running jobs changes, not on every progress line, so that a job's threads do not
  // flap between two counts.
  void share_cores() {
    running_changed_ = false;
    if (fixed_threads() || !queue_.empty() || !launcher_.resizes_running_jobs()) return;
    const std::vector<CorePool> pools = launcher_.pools();
    for (std::size_t p = 0; p < pools.size(); ++p) {
      std::vector<WorkerId> workers;
      std::vector<study::RunningJob> shares;
      for (const auto& [id, r] : running_) {
        if (r.pool != p) continue;
        workers.push_back(id);
        shares.push_back({r.job->estimated_core_hours * book_.fraction_left(*r.job), r.threads});
      }
      const std::vector<int> threads = study::shared_threads(pools[p].cores, shares);
      for (std::size_t k = 0; k < workers.size(); ++k) {
        Running& r = running_.at(workers[k]);
        if (threads[k] == r.threads || !launcher_.grant(workers[k], threads[k])) continue;
        book_.threads_granted(*r.job, threads[k], r.threads,
                              fmt::format(" on {}", launcher_.where(workers[k])));
        r.threads = threads[k];
      }
    }
  }

  void output(const LauncherEvent& output) {
    Running& r = running_.at(output.worker);
    if (!book_.output(*r.job, output.text) && !r.abandoned) {
      r.abandoned = true;  // it spoke garbage: its job has failed (the book says why)
      launcher_.abandon(output.worker);
    }
  }

  void ended(const LauncherEvent& ended) {
    const Running r = running_.at(ended.worker);
    running_.erase(ended.worker);
    running_changed_ = true;
    if (ended.stopped_from_outside && !r.abandoned && book_.requeue_stopped(*r.job, ended.ending)) {
      queue_.push_back(r.job);
      return;
    }
    if (book_.finished(*r.job, ended.status, ended.ending)) queue_.push_back(r.job);
  }

  // Jobs wait but no pool can run one (every MPI rank has left): they stay queued for the next
  // run.
  int no_worker_left() {
    book_.log(
        fmt::format("no worker is left to run {} queued job(s); run the same command to "
                    "resume them",
                    queue_.size()));
    launcher_.finish();
    book_.summary();
    return 1;
  }

  // Stops every running job at a checkpoint, for a signal or for a full disk.
  int stop() {
    const int signal = stop_signal();
    const std::string reason = signal == SIGINT    ? "SIGINT"
                               : signal == SIGTERM ? "SIGTERM"
                                                   : book_.disk_full();
    book_.log(fmt::format(
        "{}: stopping {} running job(s) at a checkpoint; {}run the same command to resume",
        signal == SIGINT    ? "interrupted"
        : signal == SIGTERM ? "terminated"
                            : reason,
        running_.size(), signal == 0 ? "free space, then " : ""));
    for (const auto& [id, r] : running_) launcher_.stop(id);
    while (!running_.empty()) {
      for (const LauncherEvent& event : launcher_.wait(std::chrono::milliseconds(500))) {
        if (!event.ended) {
          // Its last samples; when the disk is full what is left of them goes (its checkpoint
          // stays).
          const study::StudyJob& job = *running_.at(event.worker).job;
          record(job, [&] { book_.output(job, event.text); });
          continue;
        }
        const LauncherEvent& ended = event;
        const study::StudyJob& job = *running_.at(ended.worker).job;
        running_.erase(ended.worker);
        // A job that completed before it could stop is done; the others resume from their
        // checkpoints. One the database could not mark is marked interrupted by the next run (a
        // coordinator that died leaves its jobs "running").
        record(job, [&] {
          if (ended.status != 0 || book_.finished(job, ended.status, ended.ending)) {
            book_.interrupted(job, reason);
          }
        });
      }
    }
    launcher_.finish();
    return signal == SIGINT ? 130 : signal == SIGTERM ? 0 : 1;
  }

  // Runs a write to the database while stopping; false when it failed for lack of space (logged
  // once), which stopping must outlive.
  template <class Write>
  bool record(const study::StudyJob& job, Write write) {
    try {
      write();
      return true;
    } catch (const drumix::Error& e) {
      if (!drumix::is_disk_full(e)) throw;
      if (!logged_full_) book_.log(fmt::format("{}: {}", job.expanded.label, e.what()));
      logged_full_ = true;
      return false;
    }
  }

  const RunOptions& options_;
  Launcher& launcher_;
  StudyBook book_;
  std::deque<const study::StudyJob*> queue_;
  std::map<WorkerId, Running> running_;
  bool running_changed_ = false;  // a job started or ended since share_cores() last ran
  bool logged_full_ = false;      // record() has said the disk is full
};

}  // namespace

int run_coordinator(const study::Study& study, const RunOptions& options, Launcher& launcher) {
  return Coordinator(study, options, launcher).run();
}

}  // namespace sched
