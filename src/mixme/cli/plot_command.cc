// `mixme plot`: runs python/mixme_plot.py with Debian's python (matplotlib, pandas, h5py).

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mixme/cli/commands.h"
#include "mixme/core/error.h"

extern char** environ;

namespace mixme::cli {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kPlotKinds = {"curves", "archive", "relative", "generalisation",
                                             "policy-size"};

struct PlotOptions {
  std::string kind = "curves";
  std::vector<std::string> runs;
  std::string out;
  std::string name;
  std::string x = "auto";
  std::string group_by = "method";
  std::string baseline = "single";
  std::string metric = "qd_score";
  int nested_bins = 5;
  std::string formats = "png,svg";
  std::string python;
};

fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

// First of: $MIXME_PYTHON_DIR, <exe>/../share/mixme/python (installed),
// MIXME_SOURCE_DIR/python (build tree).
fs::path find_plot_script() {
  std::vector<fs::path> places;
  if (const char* dir = std::getenv("MIXME_PYTHON_DIR")) places.emplace_back(dir);
  const fs::path exe_dir = executable_dir();
  if (!exe_dir.empty()) places.push_back(exe_dir / ".." / "share" / "mixme" / "python");
#ifdef MIXME_SOURCE_DIR
  places.push_back(fs::path(MIXME_SOURCE_DIR) / "python");
#endif
  std::string searched;
  for (const fs::path& dir : places) {
    const fs::path script = dir / "mixme_plot.py";
    if (fs::is_regular_file(script)) return fs::weakly_canonical(script);
    searched += "\n  " + script.string();
  }
  throw InputError("mixme_plot.py not found; searched:" + searched +
                   "\n(set MIXME_PYTHON_DIR to the folder holding it)");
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

void run_plot(const PlotOptions& o) {
  bool known = false;
  for (const std::string& k : kPlotKinds) known = known || k == o.kind;
  if (!known) fail_unknown("--kind", o.kind, kPlotKinds);
  for (const std::string& run : o.runs) {
    if (!fs::exists(run)) throw InputError("--runs: '" + run + "' does not exist");
  }
  if (o.nested_bins < 1) {
    throw InputError("--nested-bins must be at least 1 (got " + std::to_string(o.nested_bins) +
                     ")");
  }
  std::string python = o.python;
  if (python.empty()) {
    const char* env = std::getenv("MIXME_PYTHON");
    python = env ? env : "/usr/bin/python3";
  }
  std::vector<std::string> args = {python,          find_plot_script().string(),
                                   "--kind",        o.kind,
                                   "--out",         o.out,
                                   "--x",           o.x,
                                   "--group-by",    o.group_by,
                                   "--baseline",    o.baseline,
                                   "--metric",      o.metric,
                                   "--formats",     o.formats,
                                   "--nested-bins", std::to_string(o.nested_bins)};
  if (!o.name.empty()) args.insert(args.end(), {"--name", o.name});
  args.push_back("--runs");
  args.insert(args.end(), o.runs.begin(), o.runs.end());
  std::string err;
  const int status = run_capturing_stderr(args, &err);
  while (!err.empty() && err.back() == '\n') err.pop_back();
  const std::string prefix = "mixme plot: ";
  if (err.rfind(prefix, 0) == 0) err.erase(0, prefix.size());
  if (status == 2) throw InputError(err);  // the script's own message about bad input
  if (status != 0) {
    throw std::runtime_error("plotting script failed (exit " + std::to_string(status) +
                             "): " + err);
  }
  if (!err.empty()) std::cerr << err << '\n';  // warnings
}

}  // namespace

void add_plot_command(CLI::App& app) {
  auto options = std::make_shared<PlotOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plot", "Figures (PNG, SVG + JSON description) from run folders or generalise CSVs");
  cmd->add_option("--kind", options->kind,
                  "curves | archive | relative | generalisation | policy-size")
      ->capture_default_str();
  cmd->add_option("--runs", options->runs,
                  "run folders, folders of runs, or (generalisation) CSV files")
      ->required();
  cmd->add_option("--out", options->out, "output folder")->required();
  cmd->add_option("--name", options->name, "file name stem (default: the kind)");
  cmd->add_option("--x", options->x, "curves: x axis (auto, env_steps, evaluations, iteration)")
      ->capture_default_str();
  cmd->add_option("--group-by", options->group_by, "curves: config key that names a line")
      ->capture_default_str();
  cmd->add_option("--baseline", options->baseline, "relative: the baseline method")
      ->capture_default_str();
  cmd->add_option("--metric", options->metric, "relative, policy-size: metrics.csv column")
      ->capture_default_str();
  cmd->add_option("--nested-bins", options->nested_bins,
                  "archive: bins per dimension of the 4-D nested grid")
      ->capture_default_str();
  cmd->add_option("--formats", options->formats, "comma-separated image formats")
      ->capture_default_str();
  cmd->add_option("--python", options->python,
                  "python3 with matplotlib (default $MIXME_PYTHON or /usr/bin/python3)");
  cmd->callback([options] { run_plot(*options); });
}

}  // namespace mixme::cli
