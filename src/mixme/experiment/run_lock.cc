#include "mixme/experiment/run_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "mixme/core/error.h"
#include "mixme/core/utc_time.h"

namespace mixme {
namespace {

std::string lock_path(const std::string& dir) { return dir + "/lock"; }

std::string read_holder(int fd) {
  char buf[512];
  const ssize_t n = ::pread(fd, buf, sizeof(buf) - 1, 0);
  if (n <= 0) return "an unknown process (the lock file names no holder)";
  std::string text(buf, static_cast<std::size_t>(n));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\0')) text.pop_back();
  return text;
}

std::string holder_text() {
  char host[256] = {};
  if (::gethostname(host, sizeof(host) - 1) != 0) std::strcpy(host, "?");
  return "pid=" + std::to_string(::getpid()) + " host=" + host + " since=" + utc_timestamp() + "\n";
}

}  // namespace

RunLock RunLock::acquire(const std::string& dir) {
  const std::string path = lock_path(dir);
  // The file may be replaced between open and flock (a folder moved or restored from a
  // backup): the lock counts only if the path still names the locked inode.
  for (int attempt = 0; attempt < 10; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      throw std::runtime_error("cannot open the run folder lock '" + path +
                               "': " + std::strerror(errno));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      const std::string holder = read_holder(fd);
      ::close(fd);
      if (err == EWOULDBLOCK) {
        throw InputError("run folder '" + dir + "' is in use by " + holder + " (it holds " + path +
                         "); nothing was changed. Wait for that run to end or stop it, then "
                         "retry");
      }
      throw std::runtime_error("cannot lock '" + path + "': " + std::strerror(err));
    }
    struct stat held {
    }, named{};
    if (::fstat(fd, &held) == 0 && ::stat(path.c_str(), &named) == 0 &&
        held.st_ino == named.st_ino && held.st_dev == named.st_dev) {
      // Best effort: the lock holds even if a full disk keeps the holder's name out.
      const std::string text = holder_text();
      if (::ftruncate(fd, 0) == 0) {
        [[maybe_unused]] const ssize_t n = ::pwrite(fd, text.data(), text.size(), 0);
      }
      return RunLock(path, fd);
    }
    ::close(fd);
  }
  throw std::runtime_error("cannot lock '" + path + "': it keeps being replaced");
}

RunLock::RunLock(RunLock&& other) noexcept : path_(std::move(other.path_)), fd_(other.fd_) {
  other.fd_ = -1;
}

RunLock& RunLock::operator=(RunLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
}

std::string run_lock_holder(const std::string& dir) {
  const std::string path = lock_path(dir);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return "";
  std::string holder;
  if (::flock(fd, LOCK_SH | LOCK_NB) != 0) holder = read_holder(fd);
  ::close(fd);
  return holder;
}

}  // namespace mixme
