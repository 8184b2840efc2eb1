#pragma once
// Training runs in a run folder: a new run, or the resume of one from its checkpoint. The
// loop checks stop_signal() between iterations; a stop writes a checkpoint and ends the run
// as "interrupted".

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mixme/algorithm/iteration_metrics.h"
#include "mixme/core/evaluator.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/run_folder.h"

namespace mixme {

class Task;

struct TrainOptions {
  bool quiet = false;  // no progress on stderr (log.txt still gets it)
  // Called after each iteration's metrics row is written (tests, sweeps).
  std::function<void(const IterationMetrics&)> on_iteration;
  // Scores the initial batch and the offspring instead of the task's own evaluator (MPI
  // rank 0). May be called more than once per run and must return the same evaluator.
  std::function<Evaluator*(Task&)> evaluator_for;
};

struct TrainResult {
  RunStatus status = RunStatus::kFailed;
  int signal = 0;               // the stop signal for kInterrupted
  std::uint64_t iteration = 0;  // last completed iteration
  IterationMetrics last;        // metrics of that iteration
  std::string dir;
};

// Starts a new run of cfg (validated) in dir, which must not exist or be empty; nothing is
// created until the task and archive are built. The folder gets a new run id and is locked
// for the life of the run. A failed write (full disk, I/O error) ends the run: status
// "failed", the last good checkpoint kept, std::runtime_error thrown (CLI exit 1).
TrainResult train_new_run(const ExperimentConfig& cfg, const std::string& dir,
                          const TrainOptions& options = {});

// Continues the run in dir from its checkpoint, bit for bit as if never stopped. overrides
// ("key=value") may only change iterations, checkpoint_every and checkpoint_seconds. Throws
// InputError, changing nothing on disk, for a missing, truncated, corrupt or foreign
// checkpoint (another run's id), a folder another process holds, a metrics.csv that
// disagrees with the checkpoint, or another key. metrics.csv is repaired from the
// checkpoint's record of it (rows after the checkpoint dropped, missing rows rebuilt). A
// legacy folder (no run_id) is adopted: it gets an id and a version 2 checkpoint.
TrainResult resume_run(const std::string& dir, const std::vector<std::string>& overrides = {},
                       const TrainOptions& options = {});

}  // namespace mixme
