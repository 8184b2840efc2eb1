// `mixme study`: run a study plan unit by unit (run), show what is recorded (status), and
// rebuild RESULTS.md and its figures from the recorded data (report). docs/STUDY.md.

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mixme/cli/commands.h"
#include "mixme/cli/python_script.h"
#include "mixme/core/error.h"
#include "mixme/experiment/stop_signal.h"
#include "mixme/experiment/study.h"

extern char** environ;

namespace mixme::cli {
namespace {

namespace fs = std::filesystem;

struct StudyCommand {
  std::vector<std::string> plans;
  std::string only;
  std::string results;
  std::string runs;
  std::uint64_t threads = 0;
  std::size_t max_units = 0;
  bool commit = false;
  bool quiet = false;
  std::string out = "RESULTS.md";
  std::string figures;
  std::string python;
};

// Runs argv (searching PATH), returns its exit status.
int spawn_wait(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  std::fflush(stdout);
  const int rc = posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (rc != 0) throw std::runtime_error("cannot run " + args[0] + ": " + strerror(rc));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Commits one recorded unit folder (only its files) in the git repository holding it.
void commit_unit(const StudyPlan& plan, const StudyUnit& unit, const std::string& dir) {
  const std::string message = "results: " + plan.name + " " + unit.id();
  const fs::path plan_copy = fs::path(dir).parent_path().parent_path().parent_path() / "plan.yaml";
  std::vector<std::string> add = {"git", "-C", dir, "add", "--", "."};
  std::vector<std::string> commit = {"git", "-C", dir, "commit", "-q", "-m", message, "--", "."};
  if (fs::exists(plan_copy)) {
    add.push_back(fs::absolute(plan_copy).string());
    commit.push_back(fs::absolute(plan_copy).string());
  }
  if (spawn_wait(add) != 0 || spawn_wait(commit) != 0) {
    std::fprintf(stderr, "mixme: warning: could not commit %s (it stays recorded on disk)\n",
                 dir.c_str());
  }
}

StudyOptions options_of(const StudyCommand& c) {
  StudyOptions o;
  o.results_dir = c.results;
  o.runs_dir = c.runs;
  o.only = c.only;
  o.threads = c.threads;
  o.max_units = c.max_units;
  o.quiet = c.quiet;
  o.print = [](const std::string& line) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  };
  return o;
}

const StudyPlan& the_plan(const std::vector<StudyPlan>& plans, const char* command) {
  if (plans.size() != 1) {
    throw InputError(std::string("study ") + command + " takes one --plan (got " +
                     std::to_string(plans.size()) + ")");
  }
  return plans.front();
}

std::vector<StudyPlan> read_plans(const StudyCommand& c) {
  std::vector<StudyPlan> plans;
  for (const auto& p : c.plans) plans.push_back(read_study_plan(p));
  return plans;
}

void run_command(const StudyCommand& c) {
  const auto plans = read_plans(c);
  const StudyPlan& plan = the_plan(plans, "run");
  StudyOptions o = options_of(c);
  if (c.commit) {
    o.on_recorded = [&plan](const StudyUnit& u, const std::string& dir) {
      commit_unit(plan, u, dir);
    };
  }
  install_stop_handlers();
  const StudyResult r = run_study(plan, o);
  std::printf("study %s: %zu of %zu units recorded (%zu this time)\n", plan.name.c_str(),
              r.recorded_total, r.units, r.recorded_now);
  if (r.signal != 0) {
    std::fprintf(stderr,
                 "mixme: study interrupted (signal %d); run the same command again to resume\n",
                 r.signal);
    throw CLI::RuntimeError(exit_code_for_signal(r.signal));
  }
}

void status_command(const StudyCommand& c) {
  const auto plans = read_plans(c);
  const StudyPlan& plan = the_plan(plans, "status");
  const StudyStatus s = study_status(plan, options_of(c));
  for (std::size_t k = 0; k < s.units.size(); ++k) {
    std::printf("%-40s %s\n", s.units[k].id().c_str(), unit_state_name(s.states[k]));
  }
  std::printf("study %s: %zu of %zu units recorded\n", plan.name.c_str(), s.recorded,
              s.units.size());
}

void report_command(const StudyCommand& c) {
  const auto plans = read_plans(c);
  if (plans.empty()) throw InputError("study report needs at least one --plan");
  if (!c.results.empty() && plans.size() > 1) {
    throw InputError("--results names one plan's results folder; give one --plan with it");
  }
  std::vector<std::string> args = {python_interpreter(c.python),
                                   find_python_script("mixme_study.py").string(), "report", "--out",
                                   c.out};
  if (!c.figures.empty()) args.insert(args.end(), {"--figures", c.figures});
  for (const auto& plan : plans) {
    const std::string dir =
        c.results.empty() ? (fs::path("results") / plan.name).string() : c.results;
    if (!fs::is_directory(dir)) {
      throw InputError("no recorded results of plan " + plan.name + " in '" + dir +
                       "' (run `mixme study run --plan " + plan.path + "` first)");
    }
    args.insert(args.end(), {"--results", dir});
  }
  run_python_script(args, "mixme study: ", "study report script");
}

void add_common(CLI::App* cmd, StudyCommand* c) {
  cmd->add_option("--plan", c->plans, "study plan (studies/*.yaml)")->required();
  cmd->add_option("--results", c->results, "recorded results folder (default results/<plan>)");
}

}  // namespace

void add_study_command(CLI::App& app) {
  auto c = std::make_shared<StudyCommand>();
  CLI::App* study = app.add_subcommand(
      "study", "run a study plan (robots x methods x seeds) unit by unit and report it");
  study->require_subcommand(1);

  CLI::App* run = study->add_subcommand(
      "run",
      "run every unit not yet recorded; resumes an interrupted unit; records each finished "
      "unit's config, metrics, generalisation and summary under results/<plan>/");
  add_common(run, c.get());
  run->add_option("--runs", c->runs, "run folders with checkpoints (default runs/<plan>)");
  run->add_option("--only", c->only, "units whose id matches this glob, e.g. 'ant/*/seed1'");
  run->add_option("--threads", c->threads, "evaluation threads (default: all)");
  run->add_option("--max-units", c->max_units, "stop after recording this many units");
  run->add_flag("--commit", c->commit, "git-commit each unit's results folder as it is recorded");
  run->add_flag("--quiet", c->quiet, "no per-iteration progress lines");
  run->callback([c] { run_command(*c); });

  CLI::App* status =
      study->add_subcommand("status", "list the plan's units: recorded, in progress, pending");
  add_common(status, c.get());
  status->add_option("--runs", c->runs, "run folders (default runs/<plan>)");
  status->add_option("--only", c->only, "units whose id matches this glob");
  status->callback([c] { status_command(*c); });

  CLI::App* report = study->add_subcommand(
      "report", "rebuild RESULTS.md and its figures from recorded results alone");
  add_common(report, c.get());
  report->add_option("--out", c->out, "the Markdown report")->capture_default_str();
  report->add_option("--figures", c->figures, "figures folder (default: beside --out)");
  report->add_option("--python", c->python, "python3 with matplotlib, pandas and numpy");
  report->callback([c] { report_command(*c); });
}

}  // namespace mixme::cli
