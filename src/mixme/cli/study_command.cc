// `mixme study`: run a study plan unit by unit (run), show what is recorded (status), list its
// units for the report (units), and rebuild RESULTS.md and its figures from the recorded data
// (report). docs/STUDY.md.

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "mixme/cli/commands.h"
#include "mixme/cli/python_script.h"
#include "mixme/core/error.h"
#include "mixme/experiment/experiment.h"
#include "mixme/experiment/run_folder.h"
#include "mixme/experiment/stop_signal.h"
#include "mixme/experiment/study.h"
#include "mixme/experiment/study_slurm.h"
#include "mixme/experiment/study_units.h"
#ifdef MIXME_WITH_MPI
#include "mixme/rollout/mpi_evaluator.h"
#include "mixme/rollout/mpi_session.h"
#include "mixme/rollout/mpi_wait.h"
#endif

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
  int ranks_per_unit = 1;
  bool commit = false;
  SlurmOptions slurm;
  std::string slurm_out;
  bool quiet = false;
  std::string out = "RESULTS.md";
  std::string figures;
  std::string python;
};

// Runs argv (searching PATH), returns its exit status.
int spawn_wait(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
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
  // Side-by-side ranks may commit at the same moment: retry while git's index is locked.
  bool ok = false;
  for (int attempt = 0; attempt < 20 && !ok; ++attempt) {
    if (attempt > 0) usleep(250000);
    ok = spawn_wait(add) == 0 && spawn_wait(commit) == 0;
  }
  if (!ok) {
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

#ifdef MIXME_WITH_MPI
// The leader (rank 0) of a group of ranks that trains units together: before a unit's first
// batch it tells the group's workers which unit (its position in the filtered plan) so they
// build the same task, and it stops them after the unit and at the end.
class GroupLeader {
 public:
  GroupLeader(MPI_Comm group, std::vector<StudyUnit> units)
      : group_(group), units_(std::move(units)) {}

  Evaluator* evaluator_for(const StudyUnit& unit, Task& task) {
    const std::size_t index = position(unit);
    if (mpi_ && index == current_) return mpi_.get();
    end_unit();
    std::uint64_t message = index;
    mpi_broadcast(&message, 1, MPI_UINT64_T, group_);
    current_ = index;
    mpi_ = std::make_unique<MpiEvaluator>(task.evaluator(), 0, group_);
    return mpi_.get();
  }

  // Stops the workers' current unit (if any) and releases them.
  void finish() {
    end_unit();
    std::uint64_t message = kDone;
    mpi_broadcast(&message, 1, MPI_UINT64_T, group_);
  }

  static constexpr std::uint64_t kDone = ~std::uint64_t{0};

 private:
  std::size_t position(const StudyUnit& unit) const {
    for (std::size_t k = 0; k < units_.size(); ++k) {
      if (units_[k].id() == unit.id()) return k;
    }
    throw std::logic_error("unit " + unit.id() + " is not in the plan");
  }
  void end_unit() {
    if (mpi_) mpi_->stop();
    mpi_.reset();
  }

  MPI_Comm group_;
  std::vector<StudyUnit> units_;
  std::unique_ptr<MpiEvaluator> mpi_;
  std::size_t current_ = 0;
};

// A worker of a group: serves the units its leader names until it is done.
void serve_group(MPI_Comm group, const std::vector<StudyUnit>& units, std::uint64_t threads) {
  install_stop_handlers();  // a forwarded signal is the leader's to act on
  for (;;) {
    std::uint64_t message = 0;
    mpi_broadcast(&message, 1, MPI_UINT64_T, group);
    if (message == GroupLeader::kDone) return;
    if (message >= units.size()) throw std::runtime_error("the group leader named no unit");
    ExperimentConfig cfg = units[message].config;
    if (threads > 0) cfg.threads = threads;
    std::unique_ptr<Task> task = make_task(cfg);
    mpi_worker_loop(task->evaluator(), group);
  }
}
#endif

// Under mpirun/srun with N ranks, --ranks-per-unit R (a divisor of N) splits the job into
// N / R groups of R consecutive ranks that run units side by side: group g takes the units at
// positions g, g + N/R, ... of the (filtered) plan, its first rank trains them and the
// others evaluate its batches. R = 1: every rank runs its own units; R = N: the whole job
// trains one unit at a time. Returns an empty result on a worker rank.
StudyResult run_maybe_distributed(const StudyPlan& plan, const StudyCommand& c, StudyOptions o) {
#ifdef MIXME_WITH_MPI
  if (MpiSession::launched_by_mpi()) {
    MpiSession session;
    if (session.size() > 1) {
      const int size = session.size(), rpu = c.ranks_per_unit;
      if (rpu < 1 || rpu > size || size % rpu != 0) {
        throw InputError("--ranks-per-unit " + std::to_string(rpu) +
                         ": give a divisor of the job's " + std::to_string(size) +
                         " ranks (1 = each rank runs its own units, " + std::to_string(size) +
                         " = one unit at a time over all of them)");
      }
      const int group_index = session.rank() / rpu, groups = size / rpu;
      o.shard = group_index;
      o.shards = groups;
      if (groups > 1) {
        if (group_index != 0) o.quiet = true;
        auto print = o.print;
        const std::string who = rpu == 1 ? "rank " + std::to_string(session.rank()) + ": "
                                         : "group " + std::to_string(group_index) + ": ";
        o.print = [print, who](const std::string& line) { print(who + line); };
      }
      if (rpu == 1) return run_study(plan, o);

      MPI_Comm group;
      MPI_Comm_split(MPI_COMM_WORLD, group_index, session.rank(), &group);
      const auto units = filter_units(study_units(plan), o.only);
      StudyResult r;
      try {
        if (session.rank() % rpu != 0) {
          serve_group(group, units, o.threads);
        } else {
          GroupLeader leader(group, units);
          o.evaluator_for = [&leader](const StudyUnit& unit, Task& task) {
            return leader.evaluator_for(unit, task);
          };
          r = run_study(plan, o);
          leader.finish();
        }
      } catch (const std::exception& e) {
        mpi_abort_job(e.what());  // the group's other ranks wait for batches: end the job
      }
      MPI_Comm_free(&group);
      return r;
    }
  }
#endif
  if (c.ranks_per_unit != 1) {
    throw InputError("--ranks-per-unit " + std::to_string(c.ranks_per_unit) +
                     " needs an MPI launch with that many ranks (mpirun -np N or srun)");
  }
  return run_study(plan, o);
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
  const StudyResult r = run_maybe_distributed(plan, c, o);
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
  if (!c.results.empty() && plans.size() > 1) {
    throw InputError("--results names one plan's results folder; give one --plan with it");
  }
  std::vector<std::string> args =
      python_module_command(python_interpreter(c.python), "mixme_study");
  args.insert(args.end(), {"report", "--out", c.out});
  if (!c.figures.empty()) args.insert(args.end(), {"--figures", c.figures});
  for (const auto& plan : plans) {
    const std::string dir =
        c.results.empty() ? (fs::path("results") / plan.name).string() : c.results;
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
  const std::string dir =
      c.results.empty() ? (fs::path("results") / plan.name).string() : c.results;
  std::printf("wrote %s\n", write_study_units(plan, dir).c_str());
}

fs::path executable_path() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path("mixme") : exe;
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
  s.mixme = s.mixme.empty() ? executable_path().string() : fs::absolute(s.mixme).string();
  s.plan = fs::absolute(plan.path).lexically_normal().string();
  s.workdir = fs::current_path().string();
  s.results_dir = c.results.empty() ? "" : fs::absolute(c.results).string();
  s.runs_dir = c.runs.empty() ? "" : fs::absolute(c.runs).string();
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
  cmd->add_option("--results", c->results, "recorded results folder (default results/<plan>)");
}

// --runs and --only, for the subcommands that go through the plan's units.
void add_unit_selection(CLI::App* cmd, StudyCommand* c) {
  cmd->add_option("--runs", c->runs, "run folders with checkpoints (default runs/<plan>)");
  cmd->add_option("--only", c->only, "units whose id matches this glob, e.g. 'ant/*/seed1'");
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
  add_unit_selection(run, c.get());
  run->add_option("--threads", c->threads, "evaluation threads (default: all)");
  run->add_option("--max-units", c->max_units, "stop after recording this many units");
  run->add_option("--ranks-per-unit", c->ranks_per_unit,
                  "under mpirun/srun: groups of R ranks run units side by side, each unit "
                  "trained by its group's first rank with the others evaluating (1 = every "
                  "rank its own units; the job's size = one unit at a time over all ranks)")
      ->capture_default_str();
  run->add_flag("--commit", c->commit, "git-commit each unit's results folder as it is recorded");
  run->add_flag("--quiet", c->quiet, "no per-iteration progress lines");
  run->callback([c] { run_command(*c); });

  CLI::App* status =
      study->add_subcommand("status", "list the plan's units: recorded, in progress, pending");
  add_common(status, c.get());
  add_unit_selection(status, c.get());
  status->callback([c] { status_command(*c); });

  CLI::App* report = study->add_subcommand(
      "report", "rebuild RESULTS.md and its figures from recorded results alone");
  add_common(report, c.get());
  report->add_option("--out", c->out, "the Markdown report")->capture_default_str();
  report->add_option("--figures", c->figures, "figures folder (default: beside --out)");
  report->add_option("--python", c->python, "python3 with matplotlib, pandas and numpy");
  report->callback([c] { report_command(*c); });

  CLI::App* units = study->add_subcommand(
      "units",
      "write results/<plan>/units.json (the plan's units, read by the report) "
      "without running anything");
  add_common(units, c.get());
  units->callback([c] { units_command(*c); });

  CLI::App* slurm = study->add_subcommand(
      "slurm",
      "write an sbatch script: one SLURM array task per unit not yet recorded (run it again "
      "later to resubmit only what is unfinished)");
  add_common(slurm, c.get());
  add_unit_selection(slurm, c.get());
  slurm->add_option("--out", c->slurm_out, "the script (default slurm/<plan>.sbatch)");
  slurm->add_option("--ranks-per-unit", c->ranks_per_unit, "MPI ranks per unit (srun --ntasks)")
      ->capture_default_str();
  slurm->add_option("--threads", c->slurm.threads, "threads per rank (--cpus-per-task)")
      ->capture_default_str();
  slurm->add_option("--time", c->slurm.time, "time limit per task")->capture_default_str();
  slurm->add_option("--partition", c->slurm.partition, "SLURM partition");
  slurm->add_option("--account", c->slurm.account, "SLURM account");
  slurm->add_option("--max-parallel", c->slurm.max_parallel,
                    "at most this many tasks at once (0 = no limit)");
  slurm->add_option("--logs", c->slurm.logs_dir, "task logs (default logs/<plan>)");
  slurm->add_option("--job-name", c->slurm.job_name, "job name (default mixme-<plan>)");
  slurm->add_option("--mixme", c->slurm.mixme, "mixme binary the tasks run (default this one)");
  slurm->callback([c] { slurm_command(*c); });
  add_study_view_command(*study);
}

}  // namespace mixme::cli
