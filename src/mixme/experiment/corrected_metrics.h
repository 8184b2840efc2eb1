#pragma once
// Corrected metrics of a final archive, after the uncertain-QD methodology (Flageat and Cully,
// "Uncertain Quality-Diversity", arXiv 2302.00463): every elite is re-evaluated K times from
// fresh initial states, re-inserted with its median fitness and mean descriptor into an empty
// archive of the same cells, and that archive's QD score, coverage and max fitness are
// reported. An archive whose fitness and descriptors were luck of one episode shrinks; a
// noiseless one corrects to itself.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mixme/archive/archive_stats.h"
#include "mixme/archive/tessellation.h"
#include "mixme/core/team.h"
#include "mixme/experiment/reevaluate.h"

namespace mixme {

struct CorrectedMetrics {
  int episodes = 0;        // K, per elite (after the step budget, see below)
  int max_episodes = 0;    // K asked for
  std::uint64_t seed = 0;  // episode e of cell c starts from stream (seed, kEvaluation, c, e)
  std::size_t archived_elites = 0;
  std::size_t diverged_elites = 0;  // elites whose median episode diverged (not re-inserted)
  double qd_offset = 0.0;
  ArchiveStats archived;        // the stored archive's stats, same offset
  ArchiveStats corrected;       // the re-inserted archive's
  std::uint64_t env_steps = 0;  // control steps the re-evaluation simulated
};

// The re-insertion: an empty archive of these cells receives team t (teams row t) at
// evals[t]'s median fitness and mean descriptor (a non-finite median is discarded; two elites
// landing in one cell keep the better); its stats with the offset.
ArchiveStats reinserted_stats(std::unique_ptr<Tessellation> cells, const TeamBatch& teams,
                              const std::vector<EliteEvaluation>& evals, double qd_offset);

// Default seed of the correction streams, apart from the generalisation's (the run seed).
inline constexpr std::uint64_t kCorrectionSeed = 0x636f7272;  // "corr"

// Re-evaluates every elite of run `episodes` (>= 1) times. With max_step_share > 0 the
// re-evaluation is held to that share of the run's training steps (checkpoint counters): one
// episode per elite is played first, and K = min(episodes, floor(max_step_share x training
// steps / steps of that pass)), at least 1. K depends only on the run and the seed, so the
// result is reproducible. Throws InputError for an empty archive or episodes < 1.
CorrectedMetrics corrected_metrics(const StoredRun& run, int episodes,
                                   std::uint64_t seed = kCorrectionSeed,
                                   double max_step_share = 0.0);

// The JSON object recorded in corrected.json and a study unit's summary.json ("corrected"):
// episodes, max_episodes, seed, qd_score, qd_score_raw, coverage, max_fitness, mean_fitness,
// num_elites, archived_elites, diverged_elites, env_steps (docs/FORMATS.md).
std::string corrected_metrics_json(const CorrectedMetrics& m);

}  // namespace mixme
