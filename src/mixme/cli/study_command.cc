// `mixme study`: run a study plan unit by unit (run), show what is recorded (status), list its
// units for the report (units), and rebuild RESULTS.md and its figures from the recorded data
// (report). docs/STUDY.md.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mixme/cli/commands.h"
#include "mixme/cli/python_script.h"
#include "mixme/core/error.h"
#include "mixme/core/process.h"
#include "mixme/experiment/run_folder.h"
#include "mixme/experiment/stop_signal.h"
#include "mixme/study/study.h"
#include "mixme/study/study_commit.h"
#include "mixme/study/study_on_ranks.h"
#include "mixme/study/study_slurm.h"
#include "mixme/study/study_units.h"

namespace mixme::cli {
namespace {

namespace fs = std::filesystem;

struct StudyCommand {
  std::vector<std::string> plans;
  StudyOptions study;  // --results, --runs, --only, --threads, --max-units, --quiet
  int ranks_per_unit = 1;
  bool commit = false;
  SlurmOptions slurm;
  std::string slurm_out;
  std::string out = "RESULTS.md";
  std::string figures;
  std::string python;
};

StudyOptions options_of(const StudyCommand& c) {
  StudyOptions o = c.study;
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
      if (!commit_study_unit(plan.name, u.id(), dir)) {
        std::fprintf(stderr, "mixme: warning: could not commit %s (it stays recorded on disk)\n",
                     dir.c_str());
      }
    };
  }
  install_stop_handlers();
  const StudyResult r = run_study_on_ranks(plan, o, c.ranks_per_unit);
  if (r.units == 0) return;  // a worker rank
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
  if (!c.study.results_dir.empty() && plans.size() > 1) {
    throw InputError("--results names one plan's results folder; give one --plan with it");
  }
  std::vector<std::string> args =
      python_module_command(python_interpreter(c.python), "mixme_study");
  args.insert(args.end(), {"report", "--out", c.out});
  if (!c.figures.empty()) args.insert(args.end(), {"--figures", c.figures});
  for (const auto& plan : plans) {
    const std::string dir = c.study.results_dir.empty() ? (fs::path("results") / plan.name).string()
                                                        : c.study.results_dir;
    if (!fs::is_directory(dir)) {
      throw InputError("no recorded results of plan " + plan.name + " in '" + dir +
                       "' (run `mixme study run --plan " + plan.path + "` first)");
    }
    write_study_units(plan, dir);  // the report reads the units from it, not the plan
    args.insert(args.end(), {"--results", dir});
  }
  run_python_script(args, "mixme: error: ", "study report script");
}

void units_command(const StudyCommand& c) {
  const auto plans = read_plans(c);
  const StudyPlan& plan = the_plan(plans, "units");
  const std::string dir = c.study.results_dir.empty() ? (fs::path("results") / plan.name).string()
                                                      : c.study.results_dir;
  std::printf("wrote %s\n", write_study_units(plan, dir).c_str());
}

// This program, for the tasks to run ("mixme" on PATH if /proc/self/exe cannot be read).
fs::path mixme_path() {
  const fs::path exe = executable_path();
  return exe.empty() ? fs::path("mixme") : exe;
}

void slurm_command(StudyCommand c) {
  const auto plans = read_plans(c);
  const StudyPlan& plan = the_plan(plans, "slurm");
  c.slurm.ranks_per_unit = c.ranks_per_unit;
  validate_slurm_options(c.slurm);
  const StudyStatus status = study_status(plan, options_of(c));
  std::vector<std::string> units;
  for (std::size_t k = 0; k < status.units.size(); ++k) {
    if (status.states[k] != UnitState::kRecorded) units.push_back(status.units[k].id());
  }
  if (units.empty()) {
    std::printf("study %s: all %zu units are recorded; nothing to submit\n", plan.name.c_str(),
                status.units.size());
    return;
  }
  SlurmOptions& s = c.slurm;
  s.mixme = s.mixme.empty() ? mixme_path().string() : fs::absolute(s.mixme).string();
  s.plan = fs::absolute(plan.path).lexically_normal().string();
  s.workdir = fs::current_path().string();
  s.results_dir = c.study.results_dir.empty() ? "" : fs::absolute(c.study.results_dir).string();
  s.runs_dir = c.study.runs_dir.empty() ? "" : fs::absolute(c.study.runs_dir).string();
  if (s.logs_dir.empty()) s.logs_dir = (fs::current_path() / "logs" / plan.name).string();
  s.logs_dir = fs::absolute(s.logs_dir).string();
  if (s.job_name.empty()) s.job_name = "mixme-" + plan.name;
  s.ranks_per_unit = c.ranks_per_unit;
  const std::string out =
      c.slurm_out.empty() ? (fs::path("slurm") / (plan.name + ".sbatch")).string() : c.slurm_out;
  if (fs::exists(out) && !fs::is_regular_file(out)) {
    throw InputError("--out '" + out + "' exists and is not a file");
  }
  const std::string script = slurm_script(units, s, "mixme study slurm --plan " + plan.path);
  if (!fs::path(out).parent_path().empty()) fs::create_directories(fs::path(out).parent_path());
  fs::create_directories(s.logs_dir);  // SLURM does not create the --output folder
  write_file_atomically(out, script);
  fs::permissions(out, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  std::printf(
      "wrote %s: %zu array tasks (units not yet recorded of %zu), %d rank(s) x %d "
      "thread(s) each; submit with: sbatch %s\n",
      out.c_str(), units.size(), status.units.size(), s.ranks_per_unit, s.threads, out.c_str());
}

void add_common(CLI::App* cmd, StudyCommand* c) {
  cmd->add_option("--plan", c->plans, "study plan (studies/*.yaml)")->required();
  cmd->add_option("--results", c->study.results_dir,
                  "recorded results folder (default results/<plan>)");
}

// add_common, --runs and --only, for the subcommands that go through the plan's units.
void add_unit_selection(CLI::App* cmd, StudyCommand* c) {
  add_common(cmd, c);
  cmd->add_option("--runs", c->study.runs_dir,
                  "run folders with checkpoints (default runs/<plan>)");
  cmd->add_option("--only", c->study.only, "units whose id matches this glob, e.g. 'ant/*/seed1'");
}

void add_ranks_per_unit(CLI::App* cmd, StudyCommand* c, const std::string& help) {
  cmd->add_option("--ranks-per-unit", c->ranks_per_unit, help)->capture_default_str();
}

void add_run_options(CLI::App* cmd, StudyCommand* c) {
  add_unit_selection(cmd, c);
  cmd->add_option("--threads", c->study.threads, "evaluation threads (default: all)");
  cmd->add_option("--max-units", c->study.max_units, "stop after recording this many units");
  add_ranks_per_unit(cmd, c,
                     "under mpirun/srun: groups of R ranks run units side by side, each unit "
                     "trained by its group's first rank with the others evaluating (1 = every "
                     "rank its own units; the job's size = one unit at a time over all ranks)");
  cmd->add_flag("--commit", c->commit, "git-commit each unit's results folder as it is recorded");
  cmd->add_flag("--quiet", c->study.quiet, "no per-iteration progress lines");
}

void add_report_options(CLI::App* cmd, StudyCommand* c) {
  add_common(cmd, c);
  cmd->add_option("--out", c->out, "the Markdown report")->capture_default_str();
  cmd->add_option("--figures", c->figures, "figures folder (default: beside --out)");
  cmd->add_option("--python", c->python, "python3 with matplotlib, pandas and numpy");
}

void add_slurm_options(CLI::App* cmd, StudyCommand* c) {
  add_unit_selection(cmd, c);
  cmd->add_option("--out", c->slurm_out, "the script (default slurm/<plan>.sbatch)");
  add_ranks_per_unit(cmd, c, "MPI ranks per unit (srun --ntasks)");
  cmd->add_option("--threads", c->slurm.threads, "threads per rank (--cpus-per-task)")
      ->capture_default_str();
  cmd->add_option("--time", c->slurm.time, "time limit per task")->capture_default_str();
  cmd->add_option("--partition", c->slurm.partition, "SLURM partition");
  cmd->add_option("--account", c->slurm.account, "SLURM account");
  cmd->add_option("--max-parallel", c->slurm.max_parallel,
                  "at most this many tasks at once (0 = no limit)");
  cmd->add_option("--logs", c->slurm.logs_dir, "task logs (default logs/<plan>)");
  cmd->add_option("--job-name", c->slurm.job_name, "job name (default mixme-<plan>)");
  cmd->add_option("--mixme", c->slurm.mixme, "mixme binary the tasks run (default this one)");
}

// A subcommand of `mixme study`: its name, help line, what it runs and the function that adds
// its options. All of them write into one StudyCommand.
struct StudySubcommand {
  const char* name;
  const char* help;
  void (*run)(const StudyCommand& c);
  void (*add_options)(CLI::App* cmd, StudyCommand* c);
};

// In `mixme study --help` order (`study view`, of view_command.cc, comes last).
const StudySubcommand kStudySubcommands[] = {
    {"run",
     "run every unit not yet recorded; resumes an interrupted unit; records each finished "
     "unit's config, metrics, generalisation and summary under results/<plan>/",
     run_command, add_run_options},
    {"status", "list the plan's units: recorded, in progress, pending", status_command,
     add_unit_selection},
    {"report", "rebuild RESULTS.md and its figures from recorded results alone", report_command,
     add_report_options},
    {"units",
     "write results/<plan>/units.json (the plan's units, read by the report) without running "
     "anything",
     units_command, add_common},
    {"slurm",
     "write an sbatch script: one SLURM array task per unit not yet recorded (run it again "
     "later to resubmit only what is unfinished)",
     [](const StudyCommand& c) { slurm_command(c); },  // a copy: it completes c.slurm
     add_slurm_options},
};

}  // namespace

void add_study_options(CLI::App* study) {
  auto c = std::make_shared<StudyCommand>();
  study->require_subcommand(1);
  for (const StudySubcommand& s : kStudySubcommands) {
    CLI::App* cmd = study->add_subcommand(s.name, s.help);
    s.add_options(cmd, c.get());
    cmd->callback([c, run = s.run] { run(*c); });
  }
  add_study_view_options(study->add_subcommand(
      "view",
      "write a study's explorer: one offline HTML file, a tab per robot with its methods' archives "
      "(one colour scale), replays and curves side by side"));
}

}  // namespace mixme::cli
