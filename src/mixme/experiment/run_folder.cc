#include "mixme/experiment/run_folder.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>

#include "mixme/core/enum_names.h"
#include "mixme/core/error.h"
#include "mixme/core/utc_time.h"

namespace mixme {

namespace fs = std::filesystem;

// The words of the status file.
constexpr EnumName<RunStatus> kRunStatusNames[] = {
    {RunStatus::kRunning, "running"},
    {RunStatus::kInterrupted, "interrupted"},
    {RunStatus::kFinished, "finished"},
    {RunStatus::kFailed, "failed"},
};

const char* run_status_name(RunStatus status) { return enum_name(kRunStatusNames, status); }

namespace {

std::string system_error(const std::string& what) { return what + ": " + std::strerror(errno); }

// The first whitespace-separated word of a one-word file (run_id, status); "" if missing.
std::string first_word(const std::string& path) {
  std::ifstream in(path);
  std::string word;
  in >> word;
  return word;
}

}  // namespace

std::string new_run_id() {
  std::random_device entropy;
  const std::uint64_t bits = (static_cast<std::uint64_t>(entropy()) << 32) ^ entropy();
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(bits));
  return utc_timestamp("%Y%m%dT%H%M%SZ") + "-" + hex;
}

void fsync_path(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(system_error("cannot open '" + path + "'"));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw std::runtime_error("fsync '" + path + "' failed: " + std::strerror(err));
}

void write_all(int fd, const std::string& bytes, const std::string& what) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      throw std::runtime_error(system_error("writing " + what + " failed"));
    }
    done += static_cast<std::size_t>(n);
  }
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(system_error("cannot write '" + tmp + "'"));
  try {
    write_all(fd, bytes, "'" + tmp + "'");
    if (::fsync(fd) != 0) throw std::runtime_error(system_error("fsync '" + tmp + "' failed"));
    if (::close(fd) != 0) {
      ::unlink(tmp.c_str());
      throw std::runtime_error(system_error("closing '" + tmp + "' failed"));
    }
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string message = system_error("renaming '" + tmp + "' to '" + path + "' failed");
    ::unlink(tmp.c_str());
    throw std::runtime_error(message);
  }
  const fs::path parent = fs::path(path).parent_path();
  fsync_path(parent.empty() ? std::string(".") : parent.string());
}

bool RunFolder::is_fresh(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return true;
  if (!fs::is_directory(dir, ec)) return false;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().filename() != "lock") return false;
  }
  return !ec;
}

RunFolder RunFolder::create(const std::string& dir) {
  std::error_code ec;
  auto refuse_used = [&dir] {
    std::error_code e;
    if (fs::exists(fs::path(dir) / "run_id", e) &&
        !fs::exists(fs::path(dir) / "checkpoint.h5", e)) {
      // A run stopped before its first checkpoint: nothing in it can be resumed.
      throw InputError("run folder '" + dir +
                       "' already exists and holds no checkpoint (a run stopped before its "
                       "first one: nothing in it can be resumed); nothing was changed. Move or "
                       "remove it (e.g. `mv " +
                       dir + " " + dir +
                       ".incomplete`) and start "
                       "again, or choose another --out");
    }
    throw InputError("run folder '" + dir +
                     "' already exists and is not empty; nothing was changed. Use "
                     "`mixme train --resume " +
                     dir + "` to continue it, or choose another --out");
  };
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw InputError("--out '" + dir + "' exists and is not a directory");
  }
  if (!is_fresh(dir)) refuse_used();
  fs::create_directories(dir, ec);
  if (ec) throw InputError("cannot create run folder '" + dir + "': " + ec.message());
  RunFolder folder(dir);
  folder.lock();
  if (!is_fresh(dir)) refuse_used();  // another process got there first
  folder.write_run_id(new_run_id());
  return folder;
}

RunFolder RunFolder::open_existing(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError("run folder '" + dir + "' does not exist");
  RunFolder folder(dir);
  if (!fs::exists(folder.checkpoint_path(), ec)) {
    throw InputError("run folder '" + dir + "' has no checkpoint (" + folder.checkpoint_path() +
                     " is missing: the run stopped before its first one, so nothing in it can "
                     "be resumed); move or remove the folder and start the run again with "
                     "`mixme train ... --out " +
                     dir + "`");
  }
  return folder;
}

void RunFolder::lock() {
  if (!lock_) lock_.emplace(RunLock::acquire(dir_));
}

std::string RunFolder::run_id() const { return first_word(run_id_path()); }

void RunFolder::write_run_id(const std::string& id) const {
  write_file_atomically(run_id_path(), id + "\n");
}

void RunFolder::write_status(RunStatus status) const {
  write_file_atomically(status_path(), std::string(run_status_name(status)) + "\n");
}

void RunFolder::write_failed_status() const noexcept {
  try {
    write_status(RunStatus::kFailed);
    return;
  } catch (...) {
  }
  // "failed\n" is no longer than "running\n": rewriting in place allocates nothing.
  const int fd = ::open(status_path().c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) return;
  static const char kWord[] = "failed\n";
  if (::pwrite(fd, kWord, sizeof(kWord) - 1, 0) == static_cast<ssize_t>(sizeof(kWord) - 1)) {
    [[maybe_unused]] const int rc = ::ftruncate(fd, sizeof(kWord) - 1);
    ::fsync(fd);
  }
  ::close(fd);
}

std::string RunFolder::read_status() const { return first_word(status_path()); }

void RunFolder::write_config(const std::string& yaml) const {
  write_file_atomically(config_path(), yaml);
}

void RunFolder::log(const std::string& line) const {
  const int fd = ::open(log_path().c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(system_error("cannot open '" + log_path() + "'"));
  try {
    // Appended piece by piece: GCC 12's -Wrestrict misfires on "'" + std::string + "'".
    std::string where(1, '\'');
    where.append(log_path()).push_back('\'');
    write_all(fd, utc_timestamp() + " " + line + "\n", where);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) throw std::runtime_error(system_error("closing '" + log_path() + "'"));
}

void RunFolder::log_best_effort(const std::string& line) const noexcept {
  try {
    log(line);
  } catch (...) {
  }
}

}  // namespace mixme
