#pragma once

#include <string>

namespace sched {

// Exclusive ownership of a study's results for one coordinator (`drumix run`): an advisory
// flock(2) on a lock file, taken without waiting. The kernel drops the lock when the holding
// process dies however it dies (kill -9, a node crash on a local disk), so a lock is never stale
// and there is nothing to clean up. The file keeps "pid host time" of the holder so that the
// refusal can name it; the file itself is left in place (its presence means nothing).
//
// Filesystems: local disks lock reliably. NFS (v4, or v3 with lockd) turns flock into a POSIX
// byte-range lock that other clients see; a filesystem mounted without lock support (some
// Lustre and NFS mounts with `nolock`/`noflock`) refuses the call, and then the study runs
// unlocked after a warning on stderr: on such a filesystem, never start two `drumix run` on one
// study.
//
// The lock can also be taken on a file that is not a lock file, the results database itself:
// flock(2) belongs to the file, not to the path, so every path that reaches it (another folder's
// --db, a symbolic or a hard link) meets the same lock. Such a file is only locked, never written
// (the holder is named by the results folder's lock file), and flock leaves SQLite's own POSIX
// locks on it alone; but the descriptor must outlive the database connection, since closing any
// descriptor of a file drops the process's POSIX locks on it.
class StudyLock {
 public:
  enum class Holder { kWritten, kNotWritten };
  // Takes the lock on `path` (created if missing) or throws drumix::Error (input kind: exit 2)
  // naming the process that holds it. `what` names the locked thing in messages. With
  // Holder::kNotWritten the file's contents are left as they are.
  StudyLock(const std::string& path, const std::string& what, Holder holder = Holder::kWritten);
  ~StudyLock();
  StudyLock(const StudyLock&) = delete;
  StudyLock& operator=(const StudyLock&) = delete;

  // The lock's descriptor, for a forked child to close: a child that kept it would hold the lock
  // after its parent died.
  int fd() const { return fd_; }
  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

}  // namespace sched
