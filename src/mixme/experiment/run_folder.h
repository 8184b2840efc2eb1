#pragma once
// The run folder of one training run (docs/FORMATS.md): config.yaml, metrics.csv,
// checkpoint.h5, log.txt and status. A folder that holds anything is never clobbered:
// create() refuses it, open_existing() continues it.

#include <fstream>
#include <string>

namespace mixme {

enum class RunStatus { kRunning, kInterrupted, kFinished, kFailed };
const char* run_status_name(RunStatus status);

class RunFolder {
 public:
  // Creates dir (and parents) for a new run. Throws InputError if dir exists and is not
  // empty, naming --resume as the way to continue it.
  static RunFolder create(const std::string& dir);
  // An existing run folder (for resume, eval, generalise); throws InputError if dir or its
  // checkpoint is missing.
  static RunFolder open_existing(const std::string& dir);

  const std::string& dir() const { return dir_; }
  std::string config_path() const { return dir_ + "/config.yaml"; }
  std::string metrics_path() const { return dir_ + "/metrics.csv"; }
  std::string checkpoint_path() const { return dir_ + "/checkpoint.h5"; }
  std::string log_path() const { return dir_ + "/log.txt"; }
  std::string status_path() const { return dir_ + "/status"; }

  // Replaces the status file atomically.
  void write_status(RunStatus status) const;
  // The status word on disk, or "" if there is none.
  std::string read_status() const;
  // Replaces config.yaml atomically.
  void write_config(const std::string& yaml) const;
  // Appends one line to log.txt, prefixed with the UTC time (flushed).
  void log(const std::string& line);

 private:
  explicit RunFolder(std::string dir) : dir_(std::move(dir)) {}
  std::string dir_;
  std::ofstream log_;
};

// Writes text to path through path.tmp + fsync + rename, so readers see old or new, never half.
void write_file_atomically(const std::string& path, const std::string& text);
// fsyncs a file or directory; throws std::runtime_error on failure.
void fsync_path(const std::string& path);

}  // namespace mixme
