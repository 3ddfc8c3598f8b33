#include "sched/study_lock.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <iostream>

#include "core/error.h"

namespace sched {

namespace {

std::string holder_of(int fd) {
  char text[512] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  if (n <= 0) return "another process";
  std::string holder(text, static_cast<std::size_t>(n));
  while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
  // "pid host time", as written below; anything else is shown as it is, cut short.
  int pid = 0;
  char host[256] = {};
  long long since = 0;
  if (std::sscanf(holder.c_str(), "%d %255s %lld", &pid, host, &since) == 3) {
    char when[64] = "?";
    const std::time_t t = static_cast<std::time_t>(since);
    std::tm tm{};
    if (::localtime_r(&t, &tm)) std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S", &tm);
    return fmt::format("drumix run, pid {} on host {}, since {}", pid, host, when);
  }
  return holder.substr(0, 200);
}

}  // namespace

StudyLock::StudyLock(const std::string& path, const std::string& what, Holder holder_kind) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw drumix::Error(
        path, fmt::format("cannot open the lock file of {}: {}", what, std::strerror(errno)));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    if (error == EWOULDBLOCK) {
      const std::string holder = holder_kind == Holder::kWritten
                                     ? holder_of(fd_)
                                     : "another `drumix run` (the lock file of the results "
                                       "folder it runs names it)";
      ::close(fd_);
      fd_ = -1;
      throw drumix::Error(path, fmt::format("{} is in use by {}: one `drumix run` at a time per "
                                            "study (status, query and report work meanwhile)",
                                            what, holder));
    }
    // No lock support on this filesystem: run, but say what that risks.
    std::cerr << fmt::format(
                     "drumix: warning: {}: cannot lock {} ({}); make sure no other `drumix run` "
                     "uses this study",
                     path, what, std::strerror(error))
              << std::endl;
    ::close(fd_);
    fd_ = -1;
    return;
  }
  if (holder_kind == Holder::kNotWritten) return;
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0 || host[0] == '\0') std::strcpy(host, "unknown");
  const std::string holder =
      fmt::format("{} {} {}\n", ::getpid(), host, static_cast<long long>(std::time(nullptr)));
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t n = ::pwrite(fd_, holder.data(), holder.size(), 0);
  }
}

StudyLock::~StudyLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the lock
}

}  // namespace sched
