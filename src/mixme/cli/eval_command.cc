// `mixme eval`: re-evaluates a run's elites over fresh episodes and prints their fitness
// statistics and descriptors.

#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mixme/cli/commands.h"
#include "mixme/cli/run_options.h"
#include "mixme/core/error.h"
#include "mixme/experiment/reevaluate.h"
#include "mixme/experiment/run_folder.h"
#include "mixme/robots/robot.h"

namespace mixme::cli {
namespace {

struct EvalCommand {
  std::string run;
  bool best = false;
  bool all = false;
  std::vector<CellIndex> cells;
  int episodes = 10;
  std::optional<std::uint64_t> seed;
  std::optional<std::uint64_t> threads;
  std::string integrator;  // empty: the run's robot.integrator
  std::string csv;
  bool force = false;
};

std::string vector_text(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%s%.3f", i ? " " : "", v[i]);
    s += buf;
  }
  return s + "]";
}

void run_eval(const EvalCommand& c) {
  if (c.best + c.all + !c.cells.empty() > 1) {
    throw InputError("choose one of --best, --cell K (repeatable) and --all");
  }
  if (!c.csv.empty()) check_output_file(c.csv, c.force, "--csv");
  StoredRun run = load_run(c.run);
  if (c.threads) run.config.threads = *c.threads;
  if (!c.integrator.empty()) {
    if (!run.config.is_robot()) {
      throw InputError("--integrator: run " + c.run + " is a benchmark task (" +
                       run.config.target() + "), not a robot");
    }
    parse_integrator(c.integrator);  // InputError naming the valid choices
    run.config.robot_integrator = c.integrator;
  }
  std::vector<CellIndex> cells;
  if (c.all) {
    cells = stored_elites(run.checkpoint);
  } else if (!c.cells.empty()) {
    cells = c.cells;
  } else {
    const CellIndex best = best_stored_elite(run.checkpoint);
    if (best < 0) throw InputError("run " + c.run + " has no elites");
    cells = {best};
  }
  const std::uint64_t seed = c.seed.value_or(run.checkpoint.seed);
  const auto results = evaluate_elites(run, cells, c.episodes, seed);

  std::printf("%s: %s, method %s, iteration %llu; %d episodes per elite, seed %llu%s\n",
              c.run.c_str(), run.config.target().c_str(), run.config.method.c_str(),
              static_cast<unsigned long long>(run.checkpoint.iteration), c.episodes,
              static_cast<unsigned long long>(seed),
              c.integrator.empty() ? "" : (", integrator " + c.integrator).c_str());
  std::printf("%6s %12s %12s %10s %12s %12s %12s %5s  %s -> %s\n", "cell", "archived", "mean",
              "std", "median", "min", "max", "div", "descriptor", "mean descriptor");
  std::string csv =
      "cell,archived_fitness,mean,std,median,min,max,episodes,diverged,archived_descriptor,"
      "mean_descriptor\n";
  for (const auto& r : results) {
    std::printf("%6lld %12.4f %12.4f %10.4f %12.4f %12.4f %12.4f %5zu  %s -> %s\n",
                static_cast<long long>(r.cell), r.archived_fitness, r.fitness.mean, r.fitness.std,
                r.fitness.median, r.fitness.min, r.fitness.max, r.diverged,
                vector_text(r.archived_descriptor).c_str(), vector_text(r.mean_descriptor).c_str());
    char row[512];
    std::snprintf(row, sizeof(row), "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%zu,%zu,",
                  static_cast<long long>(r.cell), r.archived_fitness, r.fitness.mean, r.fitness.std,
                  r.fitness.median, r.fitness.min, r.fitness.max, r.episodes, r.diverged);
    csv += row + vector_text(r.archived_descriptor) + "," + vector_text(r.mean_descriptor) + "\n";
  }
  if (!c.csv.empty()) {
    write_file_atomically(c.csv, csv);
    std::printf("wrote %s\n", c.csv.c_str());
  }
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto c = std::make_shared<EvalCommand>();
  CLI::App* cmd = app.add_subcommand(
      "eval", "re-evaluate a run's elites over fresh episodes: fitness mean/std/median/min/max");
  cmd->add_option("--run", c->run, "run folder (with checkpoint.h5)")->required();
  cmd->add_flag("--best", c->best, "the elite with the highest archived fitness (the default)");
  cmd->add_option("--cell", c->cells, "these archive cells (repeatable)")
      ->check(whole_number(0, std::numeric_limits<std::int64_t>::max()))
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_flag("--all", c->all, "every elite");
  cmd->add_option("--episodes", c->episodes, "episodes per elite")
      ->check(whole_number(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--seed", c->seed, "seed of the episodes' initial states (default: the run's)")
      ->check(whole_number(0, std::numeric_limits<std::uint64_t>::max()));
  cmd->add_option("--threads", c->threads, "evaluation threads (default: the run's config)")
      ->check(whole_number(0, 4096));
  cmd->add_option("--integrator", c->integrator,
                  "re-evaluate under this physics integrator instead of the run's "
                  "(robot.integrator: " +
                      integrator_help() + ")");
  cmd->add_option("--csv", c->csv, "also write the table as CSV to this file");
  cmd->add_flag("--force", c->force, "overwrite the --csv file if it exists");
  cmd->callback([c] { run_eval(*c); });
}

}  // namespace mixme::cli
