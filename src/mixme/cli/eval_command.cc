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
  StoredRunOptions stored{10};
  bool best = false;
  bool all = false;
  std::vector<CellIndex> cells;
  std::string integrator;  // empty: the run's robot.integrator
  std::string csv;
  bool force = false;
};

void run_eval(const EvalCommand& c) {
  if (c.best + c.all + !c.cells.empty() > 1) {
    throw InputError("choose one of --best, --cell K (repeatable) and --all");
  }
  if (!c.csv.empty()) check_output_file(c.csv, c.force, "--csv");
  StoredRun run = load_stored_run(c.stored);
  if (!c.integrator.empty()) {
    if (!run.config.is_robot()) {
      throw InputError("--integrator: run " + c.stored.run + " is a benchmark task (" +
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
    if (best < 0) throw InputError("run " + c.stored.run + " has no elites");
    cells = {best};
  }
  const std::uint64_t seed = c.stored.seed.value_or(run.checkpoint.seed);
  const auto results = evaluate_elites(run, cells, c.stored.episodes, seed);

  std::printf("%s: %s, method %s, iteration %llu; %d episodes per elite, seed %llu%s\n",
              c.stored.run.c_str(), run.config.target().c_str(), run.config.method.c_str(),
              static_cast<unsigned long long>(run.checkpoint.iteration), c.stored.episodes,
              static_cast<unsigned long long>(seed),
              c.integrator.empty() ? "" : (", integrator " + c.integrator).c_str());
  std::printf("%6s %12s %12s %10s %12s %12s %12s %5s  %s -> %s\n", "cell", "archived", "mean",
              "std", "median", "min", "max", "div", "descriptor", "mean descriptor");
  for (const auto& r : results) {
    std::printf("%6lld %12.4f %12.4f %10.4f %12.4f %12.4f %12.4f %5zu  %s -> %s\n",
                static_cast<long long>(r.cell), r.archived_fitness, r.fitness.mean, r.fitness.std,
                r.fitness.median, r.fitness.min, r.fitness.max, r.diverged,
                descriptor_text(r.archived_descriptor).c_str(),
                descriptor_text(r.mean_descriptor).c_str());
  }
  if (!c.csv.empty()) {
    write_output_file(c.csv, elite_evaluations_csv(results));
  }
}

}  // namespace

void add_eval_options(CLI::App* cmd) {
  EvalCommand* c = bind_command(cmd, run_eval);
  add_stored_run_options(cmd, &c->stored, "episodes per elite", 1000000, "the run's");
  cmd->add_flag("--best", c->best, "the elite with the highest archived fitness (the default)");
  cmd->add_option("--cell", c->cells, "these archive cells (repeatable)")
      ->check(whole_number(0, std::numeric_limits<std::int64_t>::max()))
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_flag("--all", c->all, "every elite");
  cmd->add_option("--integrator", c->integrator,
                  "re-evaluate under this physics integrator instead of the run's "
                  "(robot.integrator: " +
                      integrator_help() + ")");
  add_output_file_options(cmd, "--csv", &c->csv, "also write the table as CSV to this file",
                          &c->force);
}

}  // namespace mixme::cli
