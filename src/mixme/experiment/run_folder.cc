#include "mixme/experiment/run_folder.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "mixme/core/error.h"

namespace mixme {

namespace fs = std::filesystem;

const char* run_status_name(RunStatus status) {
  switch (status) {
    case RunStatus::kRunning:
      return "running";
    case RunStatus::kInterrupted:
      return "interrupted";
    case RunStatus::kFinished:
      return "finished";
    case RunStatus::kFailed:
      return "failed";
  }
  return "failed";
}

void fsync_path(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw std::runtime_error("cannot open '" + path + "': " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw std::runtime_error("fsync '" + path + "' failed: " + std::strerror(err));
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + tmp + "'");
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("writing '" + tmp + "' failed");
  }
  fsync_path(tmp);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    const std::string reason = ec.message();
    fs::remove(tmp, ec);  // leave nothing behind (e.g. when path is a folder)
    throw std::runtime_error("cannot write '" + path + "': " + reason);
  }
  const fs::path parent = fs::path(path).parent_path();
  fsync_path(parent.empty() ? std::string(".") : parent.string());
}

RunFolder RunFolder::create(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      throw InputError("--out '" + dir + "' exists and is not a directory");
    }
    if (!fs::is_empty(dir, ec)) {
      throw InputError("run folder '" + dir +
                       "' already exists and is not empty; nothing was changed. Use "
                       "`mixme train --resume " +
                       dir + "` to continue it, or choose another --out");
    }
  }
  fs::create_directories(dir, ec);
  if (ec) throw InputError("cannot create run folder '" + dir + "': " + ec.message());
  return RunFolder(dir);
}

RunFolder RunFolder::open_existing(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError("run folder '" + dir + "' does not exist");
  RunFolder folder(dir);
  if (!fs::exists(folder.checkpoint_path(), ec)) {
    throw InputError("run folder '" + dir + "' has no checkpoint (" + folder.checkpoint_path() +
                     " is missing)");
  }
  return folder;
}

void RunFolder::write_status(RunStatus status) const {
  write_file_atomically(status_path(), std::string(run_status_name(status)) + "\n");
}

std::string RunFolder::read_status() const {
  std::ifstream in(status_path());
  std::string word;
  in >> word;
  return word;
}

void RunFolder::write_config(const std::string& yaml) const {
  write_file_atomically(config_path(), yaml);
}

void RunFolder::log(const std::string& line) {
  if (!log_.is_open()) log_.open(log_path(), std::ios::app);
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%SZ", &utc);
  log_ << stamp << ' ' << line << '\n';
  log_.flush();
}

}  // namespace mixme
