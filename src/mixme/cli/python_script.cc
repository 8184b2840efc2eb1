#include "mixme/cli/python_script.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>

#include "mixme/core/error.h"

extern char** environ;

namespace mixme::cli {
namespace {

namespace fs = std::filesystem;

fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

// Runs argv, passing stdout through; returns the exit status and the captured stderr.
int run_capturing_stderr(const std::vector<std::string>& args, std::string* err) {
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) throw std::runtime_error(std::string("pipe: ") + strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::cout.flush();
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fds[1]);
  if (spawned != 0) {
    close(pipe_fds[0]);
    throw InputError("cannot run " + args[0] + ": " + strerror(spawned) +
                     " (set --python or MIXME_PYTHON to a python3 with matplotlib, pandas, "
                     "h5py, numpy and yaml)");
  }
  char buffer[4096];
  ssize_t n = 0;
  while ((n = read(pipe_fds[0], buffer, sizeof buffer)) > 0) err->append(buffer, n);
  close(pipe_fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

fs::path find_python_script(const std::string& file_name) {
  std::vector<fs::path> places;
  if (const char* dir = std::getenv("MIXME_PYTHON_DIR")) places.emplace_back(dir);
  const fs::path exe_dir = executable_dir();
  if (!exe_dir.empty()) places.push_back(exe_dir / ".." / "share" / "mixme" / "python");
#ifdef MIXME_SOURCE_DIR
  places.push_back(fs::path(MIXME_SOURCE_DIR) / "python");
#endif
  std::string searched;
  for (const fs::path& dir : places) {
    const fs::path script = dir / file_name;
    if (fs::is_regular_file(script)) return fs::weakly_canonical(script);
    searched += "\n  " + script.string();
  }
  throw InputError(file_name + " not found; searched:" + searched +
                   "\n(set MIXME_PYTHON_DIR to the folder holding it)");
}

std::vector<std::string> python_module_command(const std::string& interpreter,
                                               const std::string& package) {
  const fs::path dir = find_python_script(package + "/__main__.py").parent_path().parent_path();
  const char* old = std::getenv("PYTHONPATH");
  std::string path = dir.string();
  if (old != nullptr && *old != '\0') path.append(":").append(old);
  setenv("PYTHONPATH", path.c_str(), 1);
  return {interpreter, "-m", package};
}

std::string python_interpreter(const std::string& option) {
  if (!option.empty()) return option;
  const char* env = std::getenv("MIXME_PYTHON");
  return env ? env : "/usr/bin/python3";
}

void run_python_script(const std::vector<std::string>& args, const std::string& prefix,
                       const std::string& what) {
  std::string err;
  const int status = run_capturing_stderr(args, &err);
  while (!err.empty() && err.back() == '\n') err.pop_back();
  if (err.rfind(prefix, 0) == 0) err.erase(0, prefix.size());
  if (status == 2) throw InputError(err);  // the script's own message about bad input
  if (status != 0) {
    throw std::runtime_error(what + " failed (exit " + std::to_string(status) + "): " + err);
  }
  if (!err.empty()) std::cerr << err << '\n';  // warnings
}

}  // namespace mixme::cli
