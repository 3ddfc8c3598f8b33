#include "sched/thread_grant.h"

#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <string>

namespace sched {

namespace {

// The largest grant a worker takes: more threads than any machine has is a garbled line.
constexpr long kMostThreads = 4096;

}  // namespace

ThreadGrantSender::ThreadGrantSender(int fd, int initial) : fd_(fd), last_sent_(initial) {}

bool ThreadGrantSender::send(int threads) {
  if (threads == last_sent_) return false;
  const std::string line = std::to_string(threads) + "\n";
  // Never blocks, and a worker that has just exited is no SIGPIPE for the coordinator.
  ssize_t n;
  do {
    n = ::send(fd_, line.data(), line.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
  } while (n < 0 && errno == EINTR);
  if (n != static_cast<ssize_t>(line.size())) return false;
  last_sent_ = threads;
  return true;
}

ThreadGrantReceiver::ThreadGrantReceiver(int fd, int initial) : fd_(fd), latest_(initial) {}

int ThreadGrantReceiver::latest() {
  char chunk[256];
  while (true) {
    const ssize_t n = ::recv(fd_, chunk, sizeof chunk, MSG_DONTWAIT);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // nothing more now (EAGAIN), or the coordinator closed its end
    for (ssize_t k = 0; k < n; ++k) {
      const char c = chunk[k];
      if (c != '\n') {
        // A line longer than any number is garbage: keep its start, which fails below.
        if (partial_length_ < static_cast<int>(sizeof partial_) - 1)
          partial_[partial_length_++] = c;
        continue;
      }
      partial_[partial_length_] = '\0';
      char* end = nullptr;
      const long value = std::strtol(partial_, &end, 10);
      if (partial_length_ > 0 && end == partial_ + partial_length_ && value >= 1 &&
          value <= kMostThreads) {
        latest_ = static_cast<int>(value);
      }
      partial_length_ = 0;
    }
  }
  return latest_;
}

}  // namespace sched
