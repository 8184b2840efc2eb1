#pragma once
// The run folder of one training run (docs/FORMATS.md): run_id, lock, config.yaml,
// metrics.csv, checkpoint.h5, log.txt and status. A folder that holds anything is never
// clobbered: create() refuses it, open_existing() continues it. Every write is checked; a
// failed one throws std::runtime_error naming the file and the system's reason.

#include <optional>
#include <string>

#include "mixme/experiment/run_lock.h"

namespace mixme {

enum class RunStatus { kRunning, kInterrupted, kFinished, kFailed };
const char* run_status_name(RunStatus status);

// A new run identity: "<UTC yyyymmddThhmmssZ>-<16 hex digits from the OS entropy source>".
std::string new_run_id();

class RunFolder {
 public:
  // Creates dir (and parents) for a new run, takes its lock and writes its run_id file.
  // Throws InputError if dir holds anything (but a lock file), naming --resume as the way to
  // continue it, or if another process holds its lock.
  static RunFolder create(const std::string& dir);
  // An existing run folder (for resume, eval, generalise), not locked; throws InputError if
  // dir or its checkpoint is missing.
  static RunFolder open_existing(const std::string& dir);
  // True if dir does not exist or holds nothing but a lock file.
  static bool is_fresh(const std::string& dir);

  const std::string& dir() const { return dir_; }
  std::string config_path() const { return dir_ + "/config.yaml"; }
  std::string metrics_path() const { return dir_ + "/metrics.csv"; }
  std::string checkpoint_path() const { return dir_ + "/checkpoint.h5"; }
  std::string log_path() const { return dir_ + "/log.txt"; }
  std::string status_path() const { return dir_ + "/status"; }
  std::string run_id_path() const { return dir_ + "/run_id"; }

  // Takes the folder's exclusive lock for the life of this object; throws InputError naming
  // the holder if another process has it.
  void lock();
  bool locked() const { return lock_.has_value(); }

  // The folder's identity (the run_id file), or "" for a folder made before run ids.
  std::string run_id() const;
  // Writes the run_id file atomically.
  void write_run_id(const std::string& id) const;

  // Replaces the status file atomically.
  void write_status(RunStatus status) const;
  // Marks the run failed without throwing: atomically if the disk allows it, else by
  // overwriting the old word in place (needs no new blocks on a full disk).
  void write_failed_status() const noexcept;
  // The status word on disk, or "" if there is none.
  std::string read_status() const;
  // Replaces config.yaml atomically.
  void write_config(const std::string& yaml) const;
  // Appends one line to log.txt, prefixed with the UTC time.
  void log(const std::string& line) const;
  // log() that swallows a failure (for messages written while already failing).
  void log_best_effort(const std::string& line) const noexcept;

 private:
  explicit RunFolder(std::string dir) : dir_(std::move(dir)) {}
  std::string dir_;
  std::optional<RunLock> lock_;
};

// Writes bytes to path through path.tmp + fsync + rename + fsync of the folder, so readers
// see old or new, never half. On any failure path.tmp is removed, path is untouched and
// std::runtime_error names the file and the reason (e.g. "No space left on device").
void write_file_atomically(const std::string& path, const std::string& bytes);
// Writes all of bytes to fd (retrying short writes); throws std::runtime_error naming what.
void write_all(int fd, const std::string& bytes, const std::string& what);
// fsyncs a file or directory; throws std::runtime_error on failure.
void fsync_path(const std::string& path);

}  // namespace mixme
