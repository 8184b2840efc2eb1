#include "mixme/experiment/train.h"

#include <chrono>
#include <filesystem>
#include <optional>

#include "mixme/core/error.h"
#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/experiment.h"
#include "mixme/experiment/metrics_csv.h"
#include "mixme/experiment/progress.h"
#include "mixme/experiment/stop_signal.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;

// Runs iterations until cfg.iterations, a stop signal or an error; keeps the run folder's
// status, metrics, log and checkpoint current.
using Clock = std::chrono::steady_clock;

// start: when this session began (before the initial batch of a new run).
TrainResult run_loop(Experiment& exp, RunFolder& folder, MetricsCsv& csv, double wall_offset,
                     Clock::time_point start, std::optional<IterationMetrics> initial,
                     const TrainOptions& options) {
  auto wall = [&] {
    return wall_offset + std::chrono::duration<double>(Clock::now() - start).count();
  };
  MapElites& me = *exp.algorithm;
  const ExperimentConfig& cfg = exp.config;
  Progress progress(options.quiet, me.iteration(), cfg.iterations, me.counters().evaluations,
                    [&folder](const std::string& line) { folder.log(line); });
  Evaluator* evaluator =
      options.evaluator_for ? options.evaluator_for(*exp.task) : &exp.task->evaluator();
  Evaluations evals;

  TrainResult result;
  result.dir = folder.dir();
  auto save = [&] { write_checkpoint(folder.checkpoint_path(), make_checkpoint(exp, wall())); };
  auto finish_iteration = [&](const IterationMetrics& m, bool last) {
    csv.append(m, wall());
    progress.update(m, last || m.iteration == 0);
    result.iteration = m.iteration;
    result.last = m;
    if (options.on_iteration) options.on_iteration(m);
  };

  try {
    if (initial) finish_iteration(*initial, cfg.iterations == 0);
    while (me.iteration() < cfg.iterations) {
      if (stop_signal() != 0) break;
      const TeamBatch& offspring = me.ask();
      evaluator->evaluate(offspring, EvaluationKey{cfg.seed, me.iteration() + 1, 0}, &evals);
      const IterationMetrics m = me.tell(evals);
      finish_iteration(m, m.iteration == cfg.iterations);
      if (cfg.checkpoint_every > 0 && m.iteration % cfg.checkpoint_every == 0 &&
          m.iteration < cfg.iterations) {
        save();
      }
    }
    save();
  } catch (const std::exception& e) {
    folder.log(std::string("error: ") + e.what());
    folder.write_status(RunStatus::kFailed);
    throw;
  }
  if (me.iteration() < cfg.iterations) {
    progress.update(result.last, true);  // the iteration the run stopped at
    result.signal = stop_signal();
    result.status = RunStatus::kInterrupted;
    folder.log("interrupted by signal " + std::to_string(result.signal) + " at iteration " +
               std::to_string(me.iteration()) +
               "; checkpoint written, continue with "
               "`mixme train --resume " +
               folder.dir() + "`");
  } else {
    result.status = RunStatus::kFinished;
    folder.log("finished at iteration " + std::to_string(me.iteration()) + " after " +
               format_duration(wall()));
  }
  folder.write_status(result.status);
  return result;
}

}  // namespace

TrainResult train_new_run(const ExperimentConfig& cfg, const std::string& dir,
                          const TrainOptions& options) {
  // Refuse a used folder before the (possibly slow) setup, and create it only after.
  std::error_code ec;
  if (fs::exists(dir, ec) && (!fs::is_directory(dir, ec) || !fs::is_empty(dir, ec))) {
    RunFolder::create(dir);  // throws the explanatory error
  }
  Experiment exp = build_experiment(cfg);
  RunFolder folder = RunFolder::create(dir);
  folder.write_config(config_to_yaml(exp.config));
  folder.write_status(RunStatus::kRunning);
  folder.log("mixme train: " + exp.config.target() + " method=" + exp.config.method +
             " seed=" + std::to_string(exp.config.seed) + " task=" + exp.task->spec().name +
             " agents=" + std::to_string(exp.task->spec().layout.num_agents()) +
             " genes=" + std::to_string(exp.task->spec().layout.total()) +
             " cells=" + std::to_string(exp.algorithm->archive().num_cells()));
  MetricsCsv csv = MetricsCsv::create(folder.metrics_path());
  const auto start = Clock::now();
  std::optional<IterationMetrics> initial;
  try {
    Evaluator* evaluator =
        options.evaluator_for ? options.evaluator_for(*exp.task) : &exp.task->evaluator();
    initial = exp.algorithm->initialise(*exp.task, *evaluator);
  } catch (const std::exception& e) {
    folder.log(std::string("error: ") + e.what());
    folder.write_status(RunStatus::kFailed);
    throw;
  }
  return run_loop(exp, folder, csv, 0.0, start, initial, options);
}

TrainResult resume_run(const std::string& dir, const std::vector<std::string>& overrides,
                       const TrainOptions& options) {
  RunFolder folder = RunFolder::open_existing(dir);
  const Checkpoint ckpt = read_checkpoint(folder.checkpoint_path());
  ExperimentConfig cfg = config_from_yaml(ckpt.config_yaml, "checkpoint config");
  for (const std::string& assignment : overrides) {
    const std::string key = override_key(assignment);
    if (key != "iterations") {
      throw InputError("--set " + key +
                       ": a resumed run keeps its config; only iterations may "
                       "change");
    }
    apply_config_override(assignment, &cfg);
  }
  Experiment exp = restore_experiment(ckpt, cfg);
  TrainResult result;
  result.dir = dir;
  result.iteration = ckpt.iteration;
  if (ckpt.iteration >= cfg.iterations) {
    result.status = RunStatus::kFinished;
    result.last.iteration = ckpt.iteration;
    result.last.counters = ckpt.counters;
    result.last.stats = exp.algorithm->archive().stats(exp.task->spec().qd_offset);
    return result;  // nothing to do; nothing touched
  }
  MetricsCsv csv = MetricsCsv::resume(folder.metrics_path(), ckpt.iteration);
  folder.write_config(config_to_yaml(exp.config));
  folder.write_status(RunStatus::kRunning);
  folder.log("resumed at iteration " + std::to_string(ckpt.iteration) + " of " +
             std::to_string(cfg.iterations));
  return run_loop(exp, folder, csv, ckpt.wall_time, Clock::now(), std::nullopt, options);
}

}  // namespace mixme
