#include "mixme/experiment/train.h"

#include <chrono>
#include <csignal>
#include <filesystem>
#include <optional>

#include "mixme/core/error.h"
#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/checkpoint_writer.h"
#include "mixme/experiment/experiment.h"
#include "mixme/experiment/external_task.h"
#include "mixme/experiment/metrics_csv.h"
#include "mixme/experiment/progress.h"
#include "mixme/experiment/run_identity.h"
#include "mixme/experiment/stop_signal.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A write past RLIMIT_FSIZE then fails with EFBIG (and ends the run as failed) instead of
// killing the process with SIGXFSZ before it can record anything.
void fail_writes_instead_of_dying() { std::signal(SIGXFSZ, SIG_IGN); }

// Records a failure in the folder as far as the disk allows; never throws.
void record_failure(const RunFolder& folder, const std::exception& e) {
  folder.log_best_effort(std::string("error: ") + e.what());
  folder.write_failed_status();
}

// The keys a resume may change: none of them alters the run's results.
bool resume_may_set(const std::string& key) {
  return key == "iterations" || key == "checkpoint_every" || key == "checkpoint_seconds";
}

// The evaluator the loop scores its batches with: options.evaluator_for's (e.g. MPI) or the
// task's own.
Evaluator& loop_evaluator(Experiment& exp, const TrainOptions& options) {
  return options.evaluator_for ? *options.evaluator_for(*exp.task) : exp.task->evaluator();
}

// Runs iterations until cfg.iterations, a stop signal or an error; keeps the run folder's
// status, metrics, log and checkpoint current. Periodic checkpoints (every checkpoint_every
// iterations and every checkpoint_seconds) are snapshots written in the background; the
// last one (end, signal) is written before returning. start: when this session began
// (before the initial batch of a new run).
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
  Evaluator& evaluator = loop_evaluator(exp, options);

  TrainResult result;
  result.dir = folder.dir();
  auto snapshot = [&] {
    Checkpoint ckpt = make_checkpoint(exp, wall());
    ckpt.metrics_rows = csv.rows();
    return ckpt;
  };
  auto finish_iteration = [&](const IterationMetrics& m, bool last) {
    csv.append(m, wall());
    progress.update(m, last || m.iteration == 0);
    result.iteration = m.iteration;
    result.last = m;
    if (options.on_iteration) options.on_iteration(m);
  };
  const auto period = std::chrono::duration<double>(cfg.checkpoint_seconds);
  auto last_checkpoint = Clock::now();
  bool owed = false;  // a checkpoint fell due while the writer was still busy
  auto checkpoint_due = [&](std::uint64_t iteration) {
    if (iteration >= cfg.iterations) return false;  // the final one follows
    owed = owed || (cfg.checkpoint_every > 0 && iteration % cfg.checkpoint_every == 0) ||
           (cfg.checkpoint_seconds > 0 && Clock::now() - last_checkpoint >= period);
    return owed;
  };

  CheckpointWriter writer(folder.checkpoint_path());
  try {
    if (initial) {
      finish_iteration(*initial, cfg.iterations == 0);
      // The folder is resumable from the initial batch on (a robot's costs minutes), whatever
      // the checkpoint policy (both off included: docs/RELIABILITY.md).
      if (cfg.iterations > 0) {
        writer.submit(snapshot());
        last_checkpoint = Clock::now();
      }
    }
    while (me.iteration() < cfg.iterations) {
      if (stop_signal() != 0) break;
      const IterationMetrics m = me.step(evaluator);
      finish_iteration(m, m.iteration == cfg.iterations);
      writer.check();  // a failed background write ends the run now
      // A snapshot costs a copy of the archive: take it only when the writer can start on
      // it (else at the first iteration after it is free).
      if (checkpoint_due(m.iteration) && !writer.busy()) {
        writer.submit(snapshot());
        last_checkpoint = Clock::now();
        owed = false;
      }
    }
    // The last snapshot is taken once the writer is idle: never two copies of the archive
    // at once beside it (docs/RELIABILITY.md, "Memory").
    writer.drain();
    writer.write_now(snapshot());
    if (me.iteration() < cfg.iterations) {
      progress.update(result.last, true);  // the iteration the run stopped at
      result.signal = stop_signal();
      result.status = RunStatus::kInterrupted;
      folder.log("interrupted by signal " + std::to_string(result.signal) + " at iteration " +
                 std::to_string(me.iteration()) +
                 "; checkpoint written, continue with `mixme train --resume " + folder.dir() + "`");
    } else {
      result.status = RunStatus::kFinished;
      folder.log("finished at iteration " + std::to_string(me.iteration()) + " after " +
                 format_duration(wall()) + " (" + std::to_string(writer.written()) +
                 " checkpoints written)");
    }
    folder.write_status(result.status);
  } catch (const std::exception& e) {
    record_failure(folder, e);
    throw;
  }
  return result;
}

}  // namespace

TrainResult train_new_run(const ExperimentConfig& cfg, const std::string& dir,
                          const TrainOptions& options) {
  // Refuse a used folder before the (possibly slow) setup, and create it only after.
  if (!RunFolder::is_fresh(dir)) RunFolder::create(dir);  // throws the explanatory error
  Experiment exp = build_experiment(cfg);
  fail_writes_instead_of_dying();
  RunFolder folder = RunFolder::create(dir);
  exp.run_id = folder.run_id();
  std::optional<MetricsCsv> csv;
  std::optional<IterationMetrics> initial;
  const auto start = Clock::now();
  try {
    folder.write_config(config_to_yaml(exp.config));
    folder.write_status(RunStatus::kRunning);
    folder.log("mixme train: run " + exp.run_id + " " + exp.config.target() +
               " method=" + exp.config.method + " seed=" + std::to_string(exp.config.seed) +
               " task=" + exp.task->spec().name +
               " agents=" + std::to_string(exp.task->spec().layout.num_agents()) +
               " genes=" + std::to_string(exp.task->spec().layout.total()) +
               " cells=" + std::to_string(exp.algorithm->archive().num_cells()));
    csv.emplace(MetricsCsv::create(folder.metrics_path(), metrics_operators(exp.config)));
    initial = exp.algorithm->step(loop_evaluator(exp, options));  // the initial batch
  } catch (const std::exception& e) {
    record_failure(folder, e);
    throw;
  }
  return run_loop(exp, folder, *csv, 0.0, start, initial, options);
}

TrainResult resume_run(const std::string& dir, const std::vector<std::string>& overrides,
                       const TrainOptions& options) {
  RunFolder folder = RunFolder::open_existing(dir);
  folder.lock();
  // Everything is checked before anything is written: a refused resume changes nothing.
  const Checkpoint ckpt = read_checkpoint(folder.checkpoint_path());
  const RunIdentity identity = check_checkpoint_identity(folder, ckpt);
  refuse_external_run(ckpt, dir, "mixme train --resume");
  ExperimentConfig cfg = config_from_yaml(ckpt.config_yaml, "checkpoint config");
  for (const std::string& assignment : overrides) {
    const std::string key = override_key(assignment);
    if (!resume_may_set(key)) {
      throw InputError("--set " + key +
                       ": a resumed run keeps its config; only iterations, checkpoint_every "
                       "and checkpoint_seconds may change");
    }
    apply_config_override(assignment, &cfg);
  }
  validate_config(&cfg);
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
  const MetricsRepair repair = check_metrics_for_resume(folder.metrics_path(), ckpt.iteration,
                                                        ckpt.metrics_rows, metrics_operators(cfg));

  fail_writes_instead_of_dying();
  std::optional<MetricsCsv> csv;
  try {
    std::string adopted;
    if (identity == RunIdentity::kLegacy) {
      // The checkpoint (carrying the id and the metrics history) goes first: a crash between
      // the two writes leaves a legacy folder whose checkpoint already names the id to adopt.
      exp.run_id = ckpt.run_id.empty() ? new_run_id() : ckpt.run_id;
      Checkpoint upgraded = make_checkpoint(exp, ckpt.wall_time);
      upgraded.metrics_rows = repair.rows;
      write_checkpoint(folder.checkpoint_path(), upgraded);
      folder.write_run_id(exp.run_id);
      adopted = exp.run_id;
    }
    csv.emplace(MetricsCsv::resume(folder.metrics_path(), repair, metrics_operators(exp.config)));
    folder.write_config(config_to_yaml(exp.config));
    folder.write_status(RunStatus::kRunning);
    if (!adopted.empty()) {
      folder.log("legacy run folder (no run_id file): it is now run " + adopted);
    }
    if (!repair.note.empty()) folder.log(repair.note);
    folder.log("resumed run " + exp.run_id + " at iteration " + std::to_string(ckpt.iteration) +
               " of " + std::to_string(cfg.iterations));
  } catch (const std::exception& e) {
    record_failure(folder, e);
    throw;
  }
  return run_loop(exp, folder, *csv, ckpt.wall_time, Clock::now(), std::nullopt, options);
}

}  // namespace mixme
