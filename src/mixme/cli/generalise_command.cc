// `mixme generalise`: the paper's few-shot generalisation protocol on a trained run.

#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "mixme/cli/commands.h"
#include "mixme/cli/run_options.h"
#include "mixme/core/error.h"
#include "mixme/experiment/reevaluate.h"
#include "mixme/experiment/run_folder.h"

namespace mixme::cli {
namespace {

namespace fs = std::filesystem;

struct GeneraliseCommand {
  StoredRunOptions stored{100};
  std::string perturbation;
  std::string multipliers;
  std::size_t elites = 0;
  std::string out;
  bool force = false;
};

std::vector<double> parse_multipliers(const std::string& text) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      values.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError("--multipliers: '" + item + "' is not a number (e.g. 0.25,0.75,1.25)");
    }
  }
  return values;
}

void run_generalise(const GeneraliseCommand& c) {
  const StoredRun run = load_stored_run(c.stored);
  const std::vector<double> multipliers = c.multipliers.empty()
                                              ? default_multipliers(c.perturbation)
                                              : parse_multipliers(c.multipliers);
  if (!run.config.is_robot()) {
    throw InputError("generalise needs a robot run; " + c.stored.run + " trained " +
                     run.config.target());
  }
  for (double m : multipliers) make_perturbation(c.perturbation, m);
  if (c.stored.episodes < 1) throw InputError("--episodes must be at least 1");
  const std::uint64_t seed = c.stored.seed.value_or(run.checkpoint.seed);
  const std::string out =
      c.out.empty() ? (fs::path(c.stored.run) / ("generalise_" + c.perturbation + ".csv")).string()
                    : c.out;
  check_output_file(out, c.force, c.out.empty() ? "the default output" : "--out");
  std::printf("%s: %s, method %s; %s x {%s}, %d episodes per elite\n", c.stored.run.c_str(),
              run.config.target().c_str(), run.config.method.c_str(), c.perturbation.c_str(),
              c.multipliers.empty() ? "defaults" : c.multipliers.c_str(), c.stored.episodes);
  std::printf("%10s %18s %9s %14s %8s %8s\n", "multiplier", "max_median_fitness", "best_cell",
              "mean_median", "elites", "diverged");
  std::fflush(stdout);
  const auto rows = generalise(
      run, c.perturbation, multipliers, c.stored.episodes, seed,
      [](const GeneralisationRow& r) {
        std::printf("%10.3f %18.4f %9lld %14.4f %8zu %8zu\n", r.multiplier, r.max_median_fitness,
                    static_cast<long long>(r.best_cell), r.mean_median, r.num_elites, r.diverged);
        std::fflush(stdout);
      },
      c.elites);
  write_output_file(out, generalisation_csv(c.perturbation, rows));
}

}  // namespace

void add_generalise_options(CLI::App* cmd) {
  GeneraliseCommand* c = bind_command(cmd, run_generalise);
  add_stored_run_options(cmd, &c->stored, "episodes per elite and multiplier", 1000000,
                         "the run's");
  cmd->add_option("--perturbation", c->perturbation,
                  "what to perturb: " + join_choices(perturbation_names()))
      ->required()
      ->check(CLI::IsMember(perturbation_names()));
  cmd->add_option("--multipliers", c->multipliers,
                  "comma-separated multipliers (default gravity 0.25,0.75,...,4.75; leg "
                  "0.0,0.5,...,4.5)");
  cmd->add_option("--elites", c->elites,
                  "evaluate only the K elites of highest archived fitness (0 = every elite)")
      ->capture_default_str();
  add_output_file_options(cmd, "--out", &c->out,
                          "CSV file (default: RUN/generalise_<perturbation>.csv)", &c->force);
}

}  // namespace mixme::cli
