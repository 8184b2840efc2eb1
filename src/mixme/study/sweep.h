#pragma once
// Hyperparameter sweeps and multi-seed runs: a grid over config keys (e.g. iso_sigma,
// line_sigma, eta, policy.hidden) times several seeds, one run folder each, ranked by the
// mean final QD score over seeds (the paper's tuning protocol).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mixme/archive/archive_stats.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/train.h"

namespace mixme {

struct SweepAxis {
  std::string key;
  std::vector<std::string> values;  // each a --set value ("x" separates list elements)
};
// "key=v1,v2,..." -> an axis. For list keys (policy.hidden, archive.*) a value's elements
// are joined by 'x': "policy.hidden=16x16,64x64". Throws InputError for an unknown key.
SweepAxis parse_sweep_axis(const std::string& text);

// "3" -> 1, 2, 3; "4,7,9" -> those seeds. Throws InputError for anything else.
// At most kMaxSeeds seeds (a count beyond it once allocated gigabytes or ran without end).
inline constexpr std::uint64_t kMaxSeeds = 10000;
std::vector<std::uint64_t> parse_seeds(const std::string& text);

struct SweepPoint {
  std::vector<std::string> assignments;  // "key=value" per axis
  std::string name;                      // folder name, e.g. "iso_sigma_0.001-eta_8"
};
// Every combination of the axes, the first axis varying slowest.
std::vector<SweepPoint> sweep_points(const std::vector<SweepAxis>& axes);

// The final numbers of a finished run folder (from its checkpoint).
struct RunSummary {
  std::string dir;
  std::uint64_t seed = 0;
  std::uint64_t iteration = 0;
  ArchiveStats stats;
};
RunSummary summarise_run(const std::string& dir);

// Runs (or, for a folder left unfinished, resumes; for a finished one, reuses) every seed of
// cfg in out_dir/seed_<s>. Stops early, returning what is done, if a run is interrupted.
// on_run sees each finished run.
std::vector<RunSummary> run_seeds(const ExperimentConfig& cfg,
                                  const std::vector<std::uint64_t>& seeds,
                                  const std::string& out_dir, const TrainOptions& options,
                                  const std::function<void(const RunSummary&)>& on_run = {},
                                  TrainResult* interrupted = nullptr);

struct SweepResult {
  SweepPoint point;
  std::vector<RunSummary> runs;
  double mean_qd_score = 0, std_qd_score = 0;
  double mean_coverage = 0, mean_max_fitness = 0;
};

// The whole sweep in out_dir/<point>/seed_<s>; results ranked by mean final QD score (best
// first). Every point is validated and checked to fit in memory (InputError) before the
// first run starts. *interrupted is set (and the sweep stops) if a run was interrupted by a signal.
std::vector<SweepResult> run_sweep(const ExperimentConfig& base, const std::vector<SweepAxis>& axes,
                                   const std::vector<std::uint64_t>& seeds,
                                   const std::string& out_dir, const TrainOptions& options,
                                   const std::function<void(const RunSummary&)>& on_run = {},
                                   TrainResult* interrupted = nullptr);

// sweep.csv: rank, one column per axis key, mean/std QD score, mean coverage, mean max
// fitness, seeds, folder.
std::string sweep_csv(const std::vector<SweepAxis>& axes, const std::vector<SweepResult>& results);

}  // namespace mixme
