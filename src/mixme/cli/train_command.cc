// `mixme train`: a new run (one seed, or several in DIR/seed_<s>) or the resume of one.

#include <cstdio>
#include <filesystem>
#include <memory>

#include "mixme/cli/commands.h"
#include "mixme/cli/run_options.h"
#include "mixme/core/error.h"
#include "mixme/experiment/mpi_training.h"
#include "mixme/experiment/reevaluate.h"
#include "mixme/experiment/stop_signal.h"
#include "mixme/experiment/train.h"
#include "mixme/study/sweep.h"

namespace mixme::cli {
namespace {

namespace fs = std::filesystem;

struct TrainCommand {
  ConfigOptions config;
  std::string out;
  std::string resume;
  std::string seeds;
  bool quiet = false;
};

void print_summary(const RunSummary& s) {
  std::printf("%s: iteration %llu, qd_score %.6g, coverage %.4f, max_fitness %.6g, elites %zu\n",
              s.dir.c_str(), static_cast<unsigned long long>(s.iteration), s.stats.qd_score,
              s.stats.coverage, s.stats.max_fitness, s.stats.num_elites);
  std::fflush(stdout);
}

[[noreturn]] void exit_interrupted(const TrainResult& r) {
  std::fprintf(stderr,
               "mixme: interrupted (signal %d) at iteration %llu; checkpoint written. "
               "Continue with: mixme train --resume %s\n",
               r.signal, static_cast<unsigned long long>(r.iteration), r.dir.c_str());
  throw CLI::RuntimeError(exit_code_for_signal(r.signal));
}

void finish(const TrainResult& r) {
  if (r.status == RunStatus::kInterrupted) exit_interrupted(r);
  print_summary(summarise_run(r.dir));
  std::printf(
      "  metrics %s/metrics.csv, archive %s/checkpoint.h5; plot: mixme plot --kind curves "
      "--runs %s --out %s/figures\n",
      r.dir.c_str(), r.dir.c_str(), r.dir.c_str(), r.dir.c_str());
}

// A folder of seed_<s> runs (from --seeds) rather than a run itself.
std::vector<std::string> seed_folders(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (fs::exists(fs::path(dir) / "checkpoint.h5", ec)) return out;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_directory() && entry.path().filename().string().rfind("seed_", 0) == 0 &&
        fs::exists(entry.path() / "checkpoint.h5")) {
      out.push_back(entry.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

void run_train(const TrainCommand& c) {
  TrainOptions options;
  options.quiet = c.quiet || is_mpi_worker_rank();
  if (!c.resume.empty()) {
    if (has_config_input(c.config) || !c.out.empty() || !c.seeds.empty()) {
      throw InputError(
          "--resume continues a run with its own config: only --set iterations=N "
          "and --quiet may accompany it");
    }
    install_stop_handlers();
    const auto seeds = seed_folders(c.resume);
    if (seeds.empty()) {
      const TrainResult r = train_on_ranks(
          [&](const TrainOptions& o) { return resume_run(c.resume, c.config.sets, o); },
          [&] { return load_run(c.resume).config; }, options);
      if (!is_mpi_worker_rank()) finish(r);
      return;
    }
    if (launched_on_several_ranks())
      throw InputError("--resume of several seeds: run one mpirun job per seed_<s>");
    for (const auto& dir : seeds) finish(resume_run(dir, c.config.sets, options));
    return;
  }
  if (c.out.empty()) throw InputError("--out DIR is required (or --resume DIR)");
  if (!c.seeds.empty() && c.config.seed) {
    throw InputError("give either --seed S (one run in --out) or --seeds (runs in --out/seed_<s>)");
  }
  const ExperimentConfig cfg = build_config(c.config);
  install_stop_handlers();
  if (c.seeds.empty()) {
    const TrainResult r =
        train_on_ranks([&](const TrainOptions& o) { return train_new_run(cfg, c.out, o); },
                       [&] { return cfg; },  // NOLINT(performance-no-automatic-move): a copy
                       options);
    if (!is_mpi_worker_rank()) finish(r);
    return;
  }
  if (launched_on_several_ranks())
    throw InputError("--seeds under mpirun: run one mpirun job per seed");
  TrainResult interrupted;
  run_seeds(cfg, parse_seeds(c.seeds), c.out, options, print_summary, &interrupted);
  if (interrupted.status == RunStatus::kInterrupted) exit_interrupted(interrupted);
}

}  // namespace

void add_train_options(CLI::App* cmd) {
  TrainCommand* c = bind_command(cmd, run_train);
  add_config_options(cmd, &c->config, true);
  cmd->add_option("--out", c->out, "run folder to create (must not exist or be empty)");
  cmd->add_option("--seeds", c->seeds,
                  "several seeds: a count (3 = seeds 1,2,3) or a list (4,7,9); runs go to "
                  "--out/seed_<s>");
  cmd->add_option("--resume", c->resume,
                  "continue the run in this folder (or every --out/seed_<s> in it) exactly");
  cmd->add_flag("--quiet", c->quiet, "no progress lines on stderr (log.txt still has them)");
}

}  // namespace mixme::cli
