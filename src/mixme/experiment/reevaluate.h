#pragma once
// Re-evaluation of a finished (or checkpointed) run's elites: `mixme eval` (fitness
// statistics over fresh episodes) and `mixme generalise` (the paper's few-shot protocol
// under gravity or leg perturbations).

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mixme/core/team.h"
#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/config.h"
#include "mixme/robots/perturbation.h"

namespace mixme {

// A run folder's checkpoint and the config it was trained with.
struct StoredRun {
  std::string dir;
  Checkpoint checkpoint;
  ExperimentConfig config;
};
// Reads only and takes no lock (checkpoints are replaced by atomic rename, so a run that is
// still training is read consistently). Throws InputError if dir is not a run folder, its
// checkpoint is unreadable or corrupt, or the checkpoint is not the folder's own run.
StoredRun load_run(const std::string& dir);

// The filled cells of a checkpoint, in cell order.
std::vector<CellIndex> stored_elites(const Checkpoint& ckpt);
// The elite with the highest fitness (lowest cell on ties); -1 when the archive is empty.
CellIndex best_stored_elite(const Checkpoint& ckpt);
// The teams of these cells as a batch.
TeamBatch stored_teams(const Checkpoint& ckpt, const std::vector<CellIndex>& cells);

struct SampleStats {
  double mean = 0, std = 0, median = 0, min = 0, max = 0;  // std: population
};
// Statistics of values (non-empty); a NaN (diverged episode) counts as -infinity.
SampleStats sample_stats(std::vector<double> values);

struct EliteEvaluation {
  CellIndex cell = -1;
  double archived_fitness = 0;
  std::vector<double> archived_descriptor;
  SampleStats fitness;
  std::vector<double> mean_descriptor;  // over the episodes
  std::size_t episodes = 0;
  std::size_t diverged = 0;             // episodes whose state became non-finite
  std::uint64_t env_steps = 0;          // control steps of its episodes
  std::vector<double> episode_fitness;  // per episode, in order (NaN: diverged)
};

// Evaluates each cell's elite `episodes` times, episode e of cell c from the initial state of
// stream (seed, kEvaluation, c, first_episode + e). Benchmarks are deterministic: every
// episode is the same. A robot's episodes stop early once *cancel reads true
// (EvaluationCancelled, rollout/rollout_evaluator.h; Ctrl-C in Python).
std::vector<EliteEvaluation> evaluate_elites(const StoredRun& run,
                                             const std::vector<CellIndex>& cells, int episodes,
                                             std::uint64_t seed,
                                             const Perturbation& perturbation = {},
                                             std::uint64_t first_episode = 0,
                                             const std::atomic<bool>* cancel = nullptr);

// "[0.125 0.500]": a descriptor with three decimals, as `mixme eval` prints it.
std::string descriptor_text(const std::vector<double>& values);
// The `mixme eval --csv` table, with a header (columns in docs/FORMATS.md): one row per
// result, numbers in full precision (%.17g), descriptors as descriptor_text.
std::string elite_evaluations_csv(const std::vector<EliteEvaluation>& results);

// The perturbations of the generalisation study and their default multipliers:
// gravity 0.25, 0.75, ..., 4.75; leg 0.0, 0.5, ..., 4.5.
std::vector<std::string> perturbation_names();
std::vector<double> default_multipliers(const std::string& perturbation);
Perturbation make_perturbation(const std::string& perturbation, double multiplier);

struct GeneralisationRow {
  double multiplier = 1.0;
  double max_median_fitness = 0;  // the protocol's number: max over elites of the median
  CellIndex best_cell = -1;       // the elite that attains it
  double best_archived_fitness = 0;
  double mean_median = 0;  // mean over elites of the median
  double median_median = 0;
  std::size_t num_elites = 0;
  std::size_t episodes = 0;
  std::size_t diverged = 0;  // diverged episodes over all elites
};

// The max_elites filled cells of highest archived fitness (ties: lower cell first), in cell
// order; every filled cell when max_elites is 0 or at least the number of elites.
std::vector<CellIndex> top_stored_elites(const Checkpoint& ckpt, std::size_t max_elites);

// max_elites filled cells spread over the descriptor space, in cell order: the best elite
// (best_stored_elite) first, then repeatedly the elite farthest (Euclidean, descriptors) from
// those chosen (ties: lower cell). Every filled cell when max_elites is 0 or at least the
// number of elites.
std::vector<CellIndex> spread_stored_elites(const Checkpoint& ckpt, std::size_t max_elites);

// Every filled cell (or the max_elites best, see top_stored_elites; or spread over the
// descriptor space when spread, see spread_stored_elites) evaluated `episodes`
// times under each multiplier of the perturbation; median per elite, max over elites. An
// elite's episodes do not depend on which other elites are evaluated. on_row sees each row as
// it is done.
std::vector<GeneralisationRow> generalise(
    const StoredRun& run, const std::string& perturbation, const std::vector<double>& multipliers,
    int episodes, std::uint64_t seed,
    const std::function<void(const GeneralisationRow&)>& on_row = {}, std::size_t max_elites = 0,
    bool spread = false);

// CSV with a header (columns in docs/FORMATS.md).
std::string generalisation_csv(const std::string& perturbation,
                               const std::vector<GeneralisationRow>& rows);

}  // namespace mixme
