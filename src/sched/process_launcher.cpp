#include "sched/process_launcher.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "core/error.h"
#include "sched/study_database.h"
#include "sched/worker.h"
#include "sched/worker_exit.h"

namespace sched {

namespace {

// In the forked child: `fd` moved to `target`, its close-on-exec flag cleared.
void move_descriptor(int fd, int target) {
  if (fd == target) {
    ::fcntl(fd, F_SETFD, 0);
  } else {
    ::dup2(fd, target);
  }
}

}  // namespace

ProcessLauncher::ProcessLauncher(const study::Study& study, std::vector<CorePool> pools,
                                 Command command, double checkpoint_every, JobRunner runner)
    : study_(study),
      pools_(std::move(pools)),
      command_(std::move(command)),
      checkpoint_every_(checkpoint_every),
      runner_(std::move(runner)) {}

ProcessLauncher::~ProcessLauncher() {
  // Only when the coordinator itself fails (an exception): its workers go with it.
  for (auto& [id, w] : workers_) {
    ::kill(w.pid, SIGKILL);
    ::waitpid(w.pid, nullptr, 0);
    ::close(w.fd);
    if (w.grant) ::close(w.grant->fd());
  }
}

std::vector<CorePool> ProcessLauncher::pools() const {
  std::vector<CorePool> free = pools_;
  for (const auto& [id, w] : workers_) --free[w.pool].slots;
  return free;
}

WorkerId ProcessLauncher::start(const study::StudyJob& job, std::size_t pool, int threads) {
  const std::string folder = job_folder(study_, job);
  std::filesystem::create_directories(folder);
  // Close-on-exec: no other worker, nor a worker's own children (gnuplot), gets these.
  int fds[2];
  int grant_fds[2] = {-1, -1};
  if (::pipe2(fds, O_CLOEXEC) != 0) throw drumix::Error("drumix run", "cannot create a pipe");
  if (command_.grants && ::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, grant_fds) != 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw drumix::Error("drumix run", "cannot create a socket pair");
  }
  const int grant_fd = command_.grants ? kGrantFd : -1;
  // Built before the fork: the child only moves descriptors and execs.
  std::vector<std::string> argv;
  if (!runner_) argv = command_.argv(job, pool, threads, grant_fd);
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  std::cout.flush();
  std::cerr.flush();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    for (const int fd : {fds[0], fds[1], grant_fds[0], grant_fds[1]}) {
      if (fd >= 0) ::close(fd);
    }
    throw drumix::Error("drumix run", "cannot fork a worker");
  }
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) _exit(kWorkerOrphaned);  // it died before prctl took effect
    // Above every descriptor the moves below write to, then into place; everything else closes
    // (the study's locks and database stay the coordinator's).
    const int protocol = ::fcntl(fds[1], F_DUPFD_CLOEXEC, 16);
    const int grants = command_.grants ? ::fcntl(grant_fds[0], F_DUPFD_CLOEXEC, 16) : -1;
    const int protocol_fd = command_.protocol_on_stdout && !runner_ ? STDOUT_FILENO : kProtocolFd;
    move_descriptor(protocol, protocol_fd);
    if (grants >= 0) move_descriptor(grants, kGrantFd);
    ::close_range(grants >= 0 ? kGrantFd + 1 : kProtocolFd + 1, ~0U, 0);
    if (protocol_fd == STDOUT_FILENO) ::close(kProtocolFd);
    if (runner_) {
      run_worker(job, folder, protocol_fd, grant_fd, checkpoint_every_, runner_, threads);
    }
    ::execvp(args[0], args.data());
    fail_worker(protocol_fd,
                fmt::format("cannot start the worker {}: {}", argv.front(), std::strerror(errno)));
  }
  ::close(fds[1]);
  if (grant_fds[0] >= 0) ::close(grant_fds[0]);
  const WorkerId id = next_id_++;
  Worker& w = workers_[id];
  w.pid = pid;
  w.pool = pool;
  w.fd = fds[0];
  if (command_.grants) w.grant.emplace(grant_fds[1], threads);
  return id;
}

std::string ProcessLauncher::where(WorkerId worker) const {
  const Worker& w = workers_.at(worker);
  return fmt::format("{} pid {}", command_.place(w.pool), w.pid);
}

bool ProcessLauncher::grant(WorkerId worker, int threads) {
  Worker& w = workers_.at(worker);
  return w.grant && w.grant->send(threads);
}

void ProcessLauncher::stop(WorkerId worker) { ::kill(workers_.at(worker).pid, SIGTERM); }

void ProcessLauncher::abandon(WorkerId worker) { ::kill(workers_.at(worker).pid, SIGKILL); }

std::vector<LauncherEvent> ProcessLauncher::wait(std::chrono::milliseconds timeout) {
  std::vector<LauncherEvent> events;
  std::vector<pollfd> fds;
  std::vector<WorkerId> ids;
  for (const auto& [id, w] : workers_) {
    fds.push_back({w.fd, POLLIN, 0});
    ids.push_back(id);
  }
  if (::poll(fds.data(), fds.size(), static_cast<int>(timeout.count())) < 0) return events;
  events.reserve(fds.size());  // one event a worker at most
  for (std::size_t k = 0; k < fds.size(); ++k) {
    if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
    char chunk[65536];
    ssize_t n;
    do {
      n = ::read(fds[k].fd, chunk, sizeof chunk);
    } while (n < 0 && errno == EINTR);
    if (n > 0) {
      events.push_back(
          LauncherEvent::output(ids[k], std::string(chunk, static_cast<std::size_t>(n))));
    } else {
      events.push_back(reap(ids[k]));  // end of its output (or a broken pipe): it has ended
    }
  }
  return events;
}

LauncherEvent ProcessLauncher::reap(WorkerId id) {
  const Worker w = workers_.at(id);
  workers_.erase(id);
  ::close(w.fd);
  if (w.grant) ::close(w.grant->fd());
  int status = 0;
  while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return LauncherEvent::end(
      id, code,
      WIFSIGNALED(status) ? fmt::format("the worker was killed by signal {}", WTERMSIG(status))
                          : fmt::format("the worker exited with status {}", code),
      stopped_from_outside(status));
}

}  // namespace sched
