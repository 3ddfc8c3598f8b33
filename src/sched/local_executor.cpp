#include "sched/local_executor.h"

#include <fmt/format.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <deque>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "sched/study_database.h"
#include "sched/worker.h"

namespace sched {

namespace {

using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_signal = 0;
void on_signal(int signal) { g_signal = signal; }

struct Running {
  const study::StudyJob* job = nullptr;
  pid_t pid = -1;
  int fd = -1;
  std::string buffer;
  std::vector<store::Sample> pending;  // samples of the current sample time, not yet written
  std::string error;
  bool done = false;
  store::JobSummary summary;
  double time = 0.0;
  double end_time = 0.0;
  double rate = 0.0;
  Clock::time_point started = Clock::now();
};

class Coordinator {
 public:
  Coordinator(const study::Study& study, const RunOptions& options)
      : study_(study),
        options_(options),
        database_(database_path(study, options.database)),
        tty_(::isatty(STDERR_FILENO) != 0) {}

  int run() {
    register_study(database_, study_);
    const int orphans = database_.interrupt_running_jobs("the coordinator stopped while it ran");
    if (orphans > 0)
      log(fmt::format("{} job(s) left running by an earlier run: restarting", orphans));
    std::map<std::string, const study::StudyJob*> by_id;
    for (const auto& job : study_.jobs) by_id[job.id()] = &job;
    std::size_t done = 0;
    for (const auto& record : database_.jobs(study_.name)) {
      if (!by_id.count(record.id)) continue;  // a job of another version of the study
      if (record.state == store::JobState::kDone) {
        ++done;
      } else {
        queue_.push_back(by_id[record.id]);
        attempts_[record.id] = 0;
      }
    }
    total_ = done + queue_.size();
    done_ = done;
    log(fmt::format("study {}: {} jobs, {} done, {} to run, {} at a time", study_.name, total_,
                    done, queue_.size(), workers()));

    struct sigaction action {};
    action.sa_handler = on_signal;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);

    Clock::time_point last_status = Clock::now();
    while (!queue_.empty() || !running_.empty()) {
      if (g_signal != 0) return stop();
      while (!queue_.empty() && running_.size() < workers()) {
        start(queue_.front());
        queue_.pop_front();
      }
      wait_for_output();
      if (Clock::now() - last_status > std::chrono::seconds(tty_ ? 2 : 30)) {
        last_status = Clock::now();
        print_status();
      }
    }
    log(fmt::format("study {}: {} of {} jobs done, {} failed", study_.name, done_, total_,
                    failed_));
    return failed_ > 0 ? 1 : 0;
  }

 private:
  std::size_t workers() const {
    if (options_.jobs > 0) return static_cast<std::size_t>(options_.jobs);
    return std::max(1u, std::thread::hardware_concurrency());
  }

  void log(const std::string& line) const { std::cerr << "drumix: " << line << std::endl; }

  void start(const study::StudyJob* job) {
    const std::string folder = study_.results_folder() + "/jobs/" + job->id();
    std::filesystem::create_directories(folder);
    {
      store::ResultsDatabase::Transaction transaction(database_);
      database_.mark_running(job->id(), fmt::format("local:{}", ::getpid()));
      // A job (re)starts from its beginning: its earlier samples, if any, are replaced.
      database_.replace_samples_from(job->id(), 0.0, {});
      transaction.commit();
    }
    int fds[2];
    if (::pipe(fds) != 0) throw drumix::Error("drumix run", "cannot create a pipe");
    std::cout.flush();
    std::cerr.flush();
    const pid_t pid = ::fork();
    if (pid < 0) throw drumix::Error("drumix run", "cannot fork a worker");
    if (pid == 0) {
      ::close(fds[0]);
      // The worker dies with its coordinator: a killed study leaves no orphan writing files.
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      run_worker(*job, folder, fds[1]);
    }
    ::close(fds[1]);
    Running r;
    r.job = job;
    r.pid = pid;
    r.fd = fds[0];
    r.end_time = job->job.end_time();
    running_.push_back(std::move(r));
    log(fmt::format("started {} ({})", job->expanded.label, job->id()));
  }

  void wait_for_output() {
    std::vector<pollfd> fds;
    for (const auto& r : running_) fds.push_back({r.fd, POLLIN, 0});
    if (::poll(fds.data(), fds.size(), 500) < 0) return;  // EINTR: a signal, seen by the loop
    for (std::size_t k = 0; k < running_.size(); ++k) {
      if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char chunk[65536];
      const ssize_t n = ::read(running_[k].fd, chunk, sizeof chunk);
      if (n > 0) {
        running_[k].buffer.append(chunk, static_cast<std::size_t>(n));
        consume(running_[k]);
      } else if (n == 0) {
        finish(k);
        return;  // indices shifted
      }
    }
  }

  void flush_samples(Running& r) {
    if (r.pending.empty()) return;
    database_.record_samples(r.job->id(), r.pending);
    database_.update_progress(r.job->id(), std::min(1.0, r.time / std::max(r.end_time, 1e-300)));
    r.pending.clear();
  }

  void consume(Running& r) {
    std::size_t start = 0;
    for (std::size_t end; (end = r.buffer.find('\n', start)) != std::string::npos;
         start = end + 1) {
      const std::string line = r.buffer.substr(start, end - start);
      std::istringstream in(line.substr(std::min<std::size_t>(2, line.size())));
      switch (line.empty() ? ' ' : line[0]) {
        case 'S': {
          store::Sample s;
          in >> s.t >> s.index_name >> s.region >> s.value;
          // A new sample time: the previous time is complete, write it in one transaction.
          if (!r.pending.empty() && r.pending.back().t != s.t) flush_samples(r);
          r.pending.push_back(s);
          break;
        }
        case 'P':
          in >> r.time >> r.end_time >> r.rate;
          break;
        case 'D':
          in >> r.summary.particles >> r.summary.steps >> r.summary.time_step >>
              r.summary.wall_seconds;
          r.done = true;
          break;
        case 'E':
          r.error = line.substr(2);
          break;
        default:
          break;
      }
    }
    r.buffer.erase(0, start);
  }

  void finish(std::size_t k) {
    Running r = std::move(running_[k]);
    running_.erase(running_.begin() + static_cast<std::ptrdiff_t>(k));
    ::close(r.fd);
    int status = 0;
    ::waitpid(r.pid, &status, 0);
    const std::string id = r.job->id();
    if (r.done && WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      store::ResultsDatabase::Transaction transaction(database_);
      flush_samples(r);
      database_.mark_done(id, r.summary);
      transaction.commit();
      ++done_;
      log(fmt::format(
          "done {} ({}) in {:.1f} s, {:.3g} particle-steps/s [{}/{}]", r.job->expanded.label, id,
          r.summary.wall_seconds,
          r.summary.wall_seconds > 0
              ? r.summary.particles * static_cast<double>(r.summary.steps) / r.summary.wall_seconds
              : 0.0,
          done_, total_));
      return;
    }
    std::string error = r.error;
    if (error.empty()) {
      error = WIFSIGNALED(status)
                  ? fmt::format("the worker was killed by signal {}", WTERMSIG(status))
                  : fmt::format("the worker exited with status {}",
                                WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    }
    {
      store::ResultsDatabase::Transaction transaction(database_);
      database_.mark_failed(id, error);
      transaction.commit();
    }
    if (++attempts_[id] <= options_.retries) {
      log(fmt::format("failed {} ({}): {}; retrying", r.job->expanded.label, id, error));
      queue_.push_back(r.job);
    } else {
      ++failed_;
      log(fmt::format("failed {} ({}): {}", r.job->expanded.label, id, error));
    }
  }

  int stop() {
    const int signal = g_signal;
    log(fmt::format("{}: stopping {} running job(s); run the same command to resume",
                    signal == SIGINT ? "interrupted" : "terminated", running_.size()));
    for (auto& r : running_) ::kill(r.pid, SIGTERM);
    for (auto& r : running_) {
      int status = 0;
      ::waitpid(r.pid, &status, 0);
      ::close(r.fd);
      store::ResultsDatabase::Transaction transaction(database_);
      database_.mark_interrupted(r.job->id(), signal == SIGINT ? "SIGINT" : "SIGTERM");
      transaction.commit();
    }
    running_.clear();
    return signal == SIGINT ? 130 : 0;
  }

  void print_status() const {
    for (const auto& r : running_) {
      const double elapsed = std::chrono::duration<double>(Clock::now() - r.started).count();
      const double eta = r.time > 0 ? elapsed * (r.end_time - r.time) / r.time : 0.0;
      log(fmt::format("  {:<28} t = {:7.2f} / {:.2f} s  {:9.3g} particle-steps/s  ETA {:.0f} s",
                      r.job->expanded.label, r.time, r.end_time, r.rate, eta));
    }
    log(fmt::format("study {}: {}/{} done, {} running, {} queued", study_.name, done_, total_,
                    running_.size(), queue_.size()));
  }

  const study::Study& study_;
  RunOptions options_;
  store::ResultsDatabase database_;
  bool tty_;
  std::deque<const study::StudyJob*> queue_;
  std::vector<Running> running_;
  std::map<std::string, int> attempts_;
  std::size_t total_ = 0;
  std::size_t done_ = 0;
  std::size_t failed_ = 0;
};

}  // namespace

int run_study(const study::Study& study, const RunOptions& options) {
  return Coordinator(study, options).run();
}

}  // namespace sched
