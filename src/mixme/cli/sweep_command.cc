// `mixme sweep`: grid search over config keys with several seeds, ranked by mean final QD
// score (the paper's hyperparameter protocol).

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mixme/cli/commands.h"
#include "mixme/cli/run_options.h"
#include "mixme/core/error.h"
#include "mixme/experiment/run_folder.h"
#include "mixme/experiment/stop_signal.h"
#include "mixme/study/sweep.h"

namespace mixme::cli {
namespace {

namespace fs = std::filesystem;

struct SweepCommand {
  ConfigOptions config;
  std::vector<std::string> grid;
  std::string seeds = "3";
  std::string out;
  bool progress = false;
};

void run_sweep_command(const SweepCommand& c) {
  if (c.config.seed) throw InputError("sweep takes its seeds from --seeds, not --seed");
  const ExperimentConfig base = build_config(c.config);
  std::vector<SweepAxis> axes;
  for (const auto& g : c.grid) axes.push_back(parse_sweep_axis(g));
  const std::vector<std::uint64_t> seeds = parse_seeds(c.seeds);
  const std::size_t points = sweep_points(axes).size();
  std::printf("sweep: %zu points x %zu seeds = %zu runs of %s into %s\n", points, seeds.size(),
              points * seeds.size(), base.target().c_str(), c.out.c_str());
  std::fflush(stdout);

  TrainOptions options;
  options.quiet = !c.progress;
  install_stop_handlers();
  TrainResult interrupted;
  const auto results = run_sweep(
      base, axes, seeds, c.out, options,
      [](const RunSummary& s) {
        std::printf("  %s: qd_score %.6g, coverage %.4f, max_fitness %.6g\n", s.dir.c_str(),
                    s.stats.qd_score, s.stats.coverage, s.stats.max_fitness);
        std::fflush(stdout);
      },
      &interrupted);
  if (interrupted.status == RunStatus::kInterrupted) {
    std::fprintf(stderr, "mixme: sweep interrupted in %s; run the same command again to continue\n",
                 interrupted.dir.c_str());
    throw CLI::RuntimeError(exit_code_for_signal(interrupted.signal));
  }
  const std::string csv_path = (fs::path(c.out) / "sweep.csv").string();
  write_file_atomically(csv_path, sweep_csv(axes, results));
  std::printf("\n%4s  %-40s %14s %12s %10s %12s\n", "rank", "point", "mean_qd_score", "std",
              "coverage", "max_fitness");
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    std::printf("%4zu  %-40s %14.6g %12.4g %10.4f %12.6g\n", i + 1, r.point.name.c_str(),
                r.mean_qd_score, r.std_qd_score, r.mean_coverage, r.mean_max_fitness);
  }
  std::printf("wrote %s\n", csv_path.c_str());
}

}  // namespace

void add_sweep_options(CLI::App* cmd) {
  SweepCommand* c = bind_command(cmd, run_sweep_command);
  add_config_options(cmd, &c->config, false);
  cmd->add_option("--grid", c->grid,
                  "an axis: key=v1,v2,... (repeatable); list values join elements with 'x', "
                  "e.g. policy.hidden=16x16,64x64")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--seeds", c->seeds, "a count (3 = seeds 1,2,3) or a list (4,7,9)")
      ->capture_default_str();
  cmd->add_option("--out", c->out, "sweep folder: <point>/seed_<s> runs and sweep.csv")->required();
  cmd->add_flag("--progress", c->progress, "show every run's progress lines on stderr");
}

}  // namespace mixme::cli
