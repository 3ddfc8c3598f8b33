#pragma once

namespace sched {

// The coordinator's word to a running worker process: how many engine threads its job may use
// from now on. When a study's queue drains, the cores of finished jobs go to the jobs still
// running (the tail of a study is where its wall time goes); the engine changes its thread count
// between chunks of steps without changing a bit of the results (dem::Engine::set_threads).
//
// Over a socket pair of records (socketpair(AF_UNIX, SOCK_SEQPACKET)), one decimal number and a
// line break per record, so a grant arrives whole or not at all: the sender never blocks (a
// grant that does not fit is dropped, the worker keeps its threads) nor dies of SIGPIPE when the
// worker has just exited, and the receiver never waits.
class ThreadGrantSender {
 public:
  // `initial`: the threads the worker started on.
  ThreadGrantSender(int fd, int initial);
  // Sends the grant when it differs from the last one sent; returns whether it went out.
  bool send(int threads);
  int last_sent() const { return last_sent_; }
  int fd() const { return fd_; }

 private:
  int fd_;
  int last_sent_;
};

class ThreadGrantReceiver {
 public:
  // `initial`: the threads the job starts on.
  ThreadGrantReceiver(int fd, int initial);
  // The newest whole grant received so far (or `initial`); a closed socket keeps the last one.
  int latest();

 private:
  int fd_;
  int latest_;
  char partial_[16] = {};
  int partial_length_ = 0;
};

}  // namespace sched
