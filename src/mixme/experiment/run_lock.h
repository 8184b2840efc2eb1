#pragma once
// The advisory lock of a run folder: DIR/lock, flock()ed exclusively by the one process that
// writes the folder (train, resume) for as long as it runs. The kernel drops the lock when
// the process ends, however it ends (exit, crash, kill -9), so a stale lock never blocks.
// The file's text names the holder (pid, host, start time) for the refusal message.

#include <string>

namespace mixme {

class RunLock {
 public:
  // Takes DIR/lock (creating it) or throws InputError naming the process that holds it.
  static RunLock acquire(const std::string& dir);

  RunLock(RunLock&& other) noexcept;
  RunLock& operator=(RunLock&& other) noexcept;
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  ~RunLock();  // releases the lock (the file stays)

  const std::string& path() const { return path_; }

 private:
  RunLock(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  std::string path_;
  int fd_ = -1;
};

// "pid=<pid> host=<host> since=<UTC time>" of the process holding DIR/lock, or "" if no
// process holds it.
std::string run_lock_holder(const std::string& dir);

}  // namespace mixme
