#include "sched/local_executor.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <deque>
#include <filesystem>
#include <iostream>
#include <vector>

#include "core/error.h"
#include "core/safe_file.h"
#include "sched/stop_signal.h"
#include "sched/study_book.h"
#include "sched/study_database.h"
#include "sched/thread_grant.h"
#include "sched/usable_cores.h"
#include "sched/worker.h"
#include "sched/worker_exit.h"

namespace sched {

namespace {

using Clock = std::chrono::steady_clock;

struct Worker {
  const study::StudyJob* job = nullptr;
  pid_t pid = -1;
  int fd = -1;              // the worker's protocol lines
  ThreadGrantSender grant;  // its engine threads; last_sent() is what it runs on
};

class LocalExecutor {
 public:
  LocalExecutor(const study::Study& study, const RunOptions& options)
      : study_(study), options_(options), book_(study, options.database, options.retries) {}

  int run() {
    const auto queue = book_.open(workers());
    queue_.assign(queue.begin(), queue.end());
    install_stop_handlers();

    const bool tty = ::isatty(STDERR_FILENO) != 0;
    Clock::time_point last_status = Clock::now();
    while (!queue_.empty() || !running_.empty()) {
      if (stop_signal() != 0 || !book_.disk_full().empty()) return stop();
      try {
        while (!queue_.empty() && running_.size() < workers() && core_free()) {
          start(queue_.front());
          queue_.pop_front();
        }
        if (running_changed_) share_cores();
        wait_for_output();
      } catch (const drumix::Error& e) {
        // The database's disk filled up (the coordinator's write, not a job's): stop every job
        // at a checkpoint, as for a job's full disk, instead of leaving them to die with us.
        if (!drumix::is_disk_full(e)) throw;
        book_.storage_full(e.what());
        return stop();
      }
      if (Clock::now() - last_status > std::chrono::seconds(tty ? 2 : 30)) {
        last_status = Clock::now();
        book_.print_status(queue_.size());
      }
    }
    book_.summary();
    return book_.exit_code();
  }

 private:
  std::size_t workers() const {
    if (options_.jobs > 0) return static_cast<std::size_t>(options_.jobs);
    return static_cast<std::size_t>(cores());
  }

  int cores() const { return options_.cores > 0 ? options_.cores : usable_cores(); }
  int cores_in_use() const {
    int in_use = 0;
    for (const auto& w : running_) in_use += w.grant.last_sent();
    return in_use;
  }

  // Whether the next job may start: in the default mode (no --jobs, no --threads-per-job) only
  // while a core is free, so that jobs given several threads are not joined by more.
  bool core_free() const {
    if (options_.jobs > 0 || options_.threads_per_job > 0 || running_.empty()) return true;
    return cores_in_use() < cores();
  }

  // The engine threads of the next job to start: --threads-per-job, or the cores that no
  // running job uses, shared among the jobs that can start now (those waiting, up to the free
  // worker slots); a remainder goes to the first of them, the largest (the queue is ordered by
  // cost), which share_cores() would give it anyway.
  int threads_for_next_job() const {
    if (options_.threads_per_job > 0) return options_.threads_per_job;
    const std::size_t slots = workers() > running_.size() ? workers() - running_.size() : 1;
    const int starting = static_cast<int>(std::max<std::size_t>(1, std::min(queue_.size(), slots)));
    const int free = std::max(0, cores() - cores_in_use());
    return std::max(1, (free + starting - 1) / starting);
  }

  // Once no job waits, every core goes to the running jobs: each gets an equal share, and the
  // jobs with the most work left (their estimated cost times the share still to simulate) one
  // more each until the cores are used up; of jobs with as much left, those on more threads
  // already. Done when the set of running jobs changes, not on every progress line, so that a
  // job's threads do not flap between two counts.
  void share_cores() {
    running_changed_ = false;
    if (options_.threads_per_job > 0 || !queue_.empty() || running_.empty()) return;
    const int total = cores();
    const int count = static_cast<int>(running_.size());
    if (count >= total) return;  // one core each at most: nothing to share
    std::vector<std::size_t> order(running_.size());
    std::vector<double> left(running_.size());
    for (std::size_t k = 0; k < running_.size(); ++k) {
      order[k] = k;
      left[k] = running_[k].job->estimated_core_hours * book_.fraction_left(*running_[k].job);
    }
    // Equal work left: the one already on more threads keeps them (no change for nothing).
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      if (left[a] != left[b]) return left[a] > left[b];
      return running_[a].grant.last_sent() > running_[b].grant.last_sent();
    });
    for (int r = 0; r < count; ++r) {
      Worker& w = running_[order[static_cast<std::size_t>(r)]];
      const int threads = total / count + (r < total % count ? 1 : 0);
      const int before = w.grant.last_sent();
      if (w.grant.send(threads)) book_.threads_granted(*w.job, threads, before, "");
    }
  }

  void start(const study::StudyJob* job) {
    const int threads = threads_for_next_job();
    const std::string folder = job_folder(study_, *job);
    std::filesystem::create_directories(folder);
    book_.started(*job, fmt::format("local:{}", ::getpid()));
    // Close-on-exec: a worker's own children (gnuplot) get neither end.
    int fds[2];
    int grant_fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw drumix::Error("drumix run", "cannot create a pipe");
    if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, grant_fds) != 0) {
      ::close(fds[0]);
      ::close(fds[1]);
      throw drumix::Error("drumix run", "cannot create a socket pair");
    }
    std::cout.flush();
    std::cerr.flush();
    const pid_t pid = ::fork();
    if (pid < 0) {
      for (const int fd : {fds[0], fds[1], grant_fds[0], grant_fds[1]}) ::close(fd);
      throw drumix::Error("drumix run", "cannot fork a worker");
    }
    if (pid == 0) {
      ::close(fds[0]);
      ::close(grant_fds[1]);
      for (const auto& w : running_) {
        ::close(w.fd);
        ::close(w.grant.fd());
      }
      for (const int fd : book_.lock_fds()) ::close(fd);  // the study's lock stays the parent's
      // The worker dies with its coordinator: a killed study leaves no orphan writing files.
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() == 1)
        _exit(kWorkerOrphaned);  // the coordinator died before prctl took effect
      run_worker(*job, folder, fds[1], grant_fds[0], options_.checkpoint_every, options_.job_runner,
                 threads);
    }
    ::close(fds[1]);
    ::close(grant_fds[0]);
    running_.push_back({job, pid, fds[0], ThreadGrantSender(grant_fds[1], threads)});
    running_changed_ = true;
  }

  void wait_for_output() {
    std::vector<pollfd> fds;
    for (const auto& w : running_) fds.push_back({w.fd, POLLIN, 0});
    if (::poll(fds.data(), fds.size(), 500) < 0) return;  // EINTR: a signal, seen by the loop
    for (std::size_t k = 0; k < running_.size(); ++k) {
      if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char chunk[65536];
      const ssize_t n = ::read(running_[k].fd, chunk, sizeof chunk);
      if (n > 0) {
        if (!book_.output(*running_[k].job, std::string(chunk, static_cast<std::size_t>(n)))) {
          ::kill(running_[k].pid, SIGKILL);  // it spoke garbage: its job has failed
        }
      } else if (n == 0) {
        finish(k);
        return;  // indices shifted
      }
    }
  }

  void finish(std::size_t k) {
    const Worker w = running_[k];
    running_.erase(running_.begin() + static_cast<std::ptrdiff_t>(k));
    running_changed_ = true;
    ::close(w.fd);
    ::close(w.grant.fd());
    int status = 0;
    ::waitpid(w.pid, &status, 0);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const std::string ending =
        WIFSIGNALED(status) ? fmt::format("the worker was killed by signal {}", WTERMSIG(status))
                            : fmt::format("the worker exited with status {}", code);
    if (stopped_from_outside(status) && book_.requeue_stopped(*w.job, ending)) {
      queue_.push_back(w.job);
      return;
    }
    if (book_.finished(*w.job, code, ending)) queue_.push_back(w.job);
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
    for (const auto& w : running_) ::kill(w.pid, SIGTERM);
    for (const auto& w : running_) {
      // Drain what the worker still says (its last samples) until it closes the pipe.
      char chunk[65536];
      ssize_t n;
      while ((n = ::read(w.fd, chunk, sizeof chunk)) != 0) {
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) break;
        if (!record(*w.job, [&] {
              book_.output(*w.job, std::string(chunk, static_cast<std::size_t>(n)));
            })) {
          continue;  // the disk is full: what is left of its output goes (its checkpoint stays)
        }
      }
      int status = 0;
      ::waitpid(w.pid, &status, 0);
      ::close(w.fd);
      ::close(w.grant.fd());
      // A job the database could not mark is marked interrupted by the next run (a coordinator
      // that died leaves its jobs "running").
      record(*w.job, [&] { book_.interrupted(*w.job, reason); });
    }
    running_.clear();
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

  const study::Study& study_;
  RunOptions options_;
  StudyBook book_;
  std::deque<const study::StudyJob*> queue_;
  std::vector<Worker> running_;
  bool running_changed_ = false;  // a job started or ended since share_cores() last ran
  bool logged_full_ = false;      // record() has said the disk is full
};

}  // namespace

int run_study(const study::Study& study, const RunOptions& options) {
  return LocalExecutor(study, options).run();
}

}  // namespace sched
