#pragma once
// Programs: the path of this one, and running another (git, python3) to its end.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace mixme {

// /proc/self/exe; empty if it cannot be read.
std::filesystem::path executable_path();

// A program that could not be started (not found, not executable): names it and the reason.
class SpawnError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ProcessResult {
  int status = 0;   // the exit code, or 128 + the signal that ended it
  std::string err;  // its stderr, when captured
};

// Runs args (args[0] is searched on PATH unless it holds a '/'), stdout passed through, and
// waits for it (through EINTR). capture_stderr: its stderr goes into the result's err instead
// of this process's stderr. Throws SpawnError if it cannot be started.
ProcessResult run_process(const std::vector<std::string>& args, bool capture_stderr = false);

}  // namespace mixme
