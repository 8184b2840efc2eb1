// Corrected metrics (uncertain QD), the paper's reset-state protocol and the spread elite
// sample of the generalisation study.
#include "mixme/experiment/corrected_metrics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "../support/run_fixtures.h"
#include "../support/unique_temp_dir.h"
#include "mixme/archive/archive_factory.h"
#include "mixme/core/error.h"
#include "mixme/core/rng.h"
#include "mixme/experiment/experiment.h"
#include "mixme/experiment/train.h"
#include "mixme/rollout/robot_task.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;

std::unique_ptr<Tessellation> line_of_cells(std::size_t n) {
  ArchiveConfig c;
  c.type = "grid";
  c.grid_shape = {n};
  c.low = {0.0};
  c.high = {1.0};
  return make_tessellation(c, 1);
}

// An elite at cell centre i with true fitness i, re-evaluated with noise.
EliteEvaluation noisy_elite(std::size_t i, std::size_t cells, int episodes, double noise,
                            Rng& rng) {
  EliteEvaluation e;
  e.cell = static_cast<CellIndex>(i);
  for (int k = 0; k < episodes; ++k) {
    e.episode_fitness.push_back(static_cast<double>(i) + noise * rng.normal());
  }
  e.fitness = sample_stats(e.episode_fitness);
  e.mean_descriptor = {(static_cast<double>(i) + 0.5) / static_cast<double>(cells)};
  e.episodes = static_cast<std::size_t>(episodes);
  return e;
}

// n elites of `genes` genes on a line of n cells (noisy_elite: `episodes` draws of spread
// sigma, from Rng(seed)), re-inserted with qd_offset.
ArchiveStats reinserted_line(std::size_t n, std::size_t genes, int episodes, double sigma,
                             std::uint64_t seed, double qd_offset) {
  TeamBatch teams(TeamLayout({genes}), n);
  Rng rng(seed);
  std::vector<EliteEvaluation> evals;
  for (std::size_t i = 0; i < n; ++i) evals.push_back(noisy_elite(i, n, episodes, sigma, rng));
  return reinserted_stats(line_of_cells(n), teams, evals, qd_offset);
}

TEST(CorrectedMetrics, NoiselessElitesCorrectToThemselves) {
  const std::size_t n = 10;
  const ArchiveStats s = reinserted_line(n, 3, 5, 0.0, 1, 100.0);
  EXPECT_EQ(s.num_elites, n);
  EXPECT_DOUBLE_EQ(s.coverage, 1.0);
  EXPECT_DOUBLE_EQ(s.qd_score_raw, 45.0);
  EXPECT_DOUBLE_EQ(s.qd_score, 45.0 + 100.0 * n);
  EXPECT_DOUBLE_EQ(s.max_fitness, 9.0);
}

TEST(CorrectedMetrics, NoisyElitesCorrectToTheirKnownMean) {
  // Archived values would be the luckiest draws; the median of many episodes is the truth.
  const std::size_t n = 20;
  const ArchiveStats s = reinserted_line(n, 2, 401, 2.0, 7, 0.0);
  EXPECT_EQ(s.num_elites, n);
  // 20 medians of 401 N(0, 2) draws: each within ~0.13 sd; their sum within ~0.6 sd.
  EXPECT_NEAR(s.qd_score_raw, 190.0, 2.0);
  EXPECT_NEAR(s.max_fitness, 19.0, 0.5);
}

TEST(CorrectedMetrics, DivergedAndCollidingElitesAreHandled) {
  const std::size_t n = 4;
  TeamBatch teams(TeamLayout({1}), 3);
  Rng rng(3);
  std::vector<EliteEvaluation> evals = {noisy_elite(1, n, 3, 0.0, rng),
                                        noisy_elite(2, n, 3, 0.0, rng),
                                        noisy_elite(3, n, 3, 0.0, rng)};
  evals[1].mean_descriptor = evals[0].mean_descriptor;  // lands in cell 1 too, fitness 2 wins
  evals[2].fitness = sample_stats({NAN, NAN, 5.0});     // median diverged: discarded
  const ArchiveStats s = reinserted_stats(line_of_cells(n), teams, evals, 0.0);
  EXPECT_EQ(s.num_elites, 1u);
  EXPECT_DOUBLE_EQ(s.max_fitness, 2.0);
}

class TrainedRun : public ::testing::Test {
 protected:
  static ExperimentConfig hopper(const std::string& reset_states) {
    ExperimentConfig cfg = test_support::small_hopper_config(2, 40, 16, 400);
    cfg.reset_states = reset_states;
    validate_config(&cfg);
    return cfg;
  }
  test_support::UniqueTempDir scratch_{"corrected_metrics_test"};
};

TEST_F(TrainedRun, CorrectionIsReproducibleAndHeldToItsStepShare) {
  const fs::path dir = scratch_.path() / "run";
  train_new_run(hopper("per_episode"), dir.string(), {.quiet = true});
  const StoredRun run = load_run(dir.string());
  const CorrectedMetrics a = corrected_metrics(run, 4);
  const CorrectedMetrics b = corrected_metrics(run, 4);
  EXPECT_EQ(a.episodes, 4);
  EXPECT_EQ(a.corrected.qd_score, b.corrected.qd_score);
  EXPECT_EQ(a.archived.num_elites, stored_elites(run.checkpoint).size());
  EXPECT_LE(a.corrected.num_elites, a.archived.num_elites);
  // K in two passes (1, then 3 more) equals the elites' 4 episodes in one call.
  const auto cells = stored_elites(run.checkpoint);
  const auto direct = evaluate_elites(run, cells, 4, kCorrectionSeed);
  const ArchiveStats one_pass = reinserted_stats(
      tessellation_from_centroids(archive_config(run.config), run.checkpoint.descriptor_dim,
                                  run.checkpoint.centroids),
      stored_teams(run.checkpoint, cells), direct, run.checkpoint.qd_offset);
  EXPECT_EQ(one_pass.num_elites, a.corrected.num_elites);
  EXPECT_NEAR(one_pass.qd_score, a.corrected.qd_score, 1e-9 * std::abs(one_pass.qd_score));
  // A tiny step share leaves one episode per elite.
  const CorrectedMetrics low = corrected_metrics(run, 8, kCorrectionSeed, 1e-6);
  EXPECT_EQ(low.episodes, 1);
  EXPECT_EQ(low.max_episodes, 8);
  EXPECT_THROW(corrected_metrics(run, 0), InputError);
}

TEST_F(TrainedRun, PerSlotResetStatesRepeatAcrossIterations) {
  // The same teams scored as iterations 0 and 5: per_slot gives the same episodes (the
  // states are drawn once per slot), per_episode fresh ones.
  for (const char* mode : {"per_slot", "per_episode"}) {
    const ExperimentConfig cfg = hopper(mode);
    auto task = make_task(cfg);
    TeamBatch teams(task->spec().layout, 6);
    task->initialise(&teams, 11);
    Evaluations first, later;
    task->evaluator().evaluate(teams, EvaluationKey{4, 0, 0}, &first);
    task->evaluator().evaluate(teams, EvaluationKey{4, 5, 0}, &later);
    if (std::string(mode) == "per_slot") {
      EXPECT_EQ(first.fitness, later.fitness) << mode;
      EXPECT_EQ(first.descriptors, later.descriptors) << mode;
    } else {
      EXPECT_NE(first.fitness, later.fitness) << mode;
    }
    // Slot b's state does not depend on how the batch is split.
    Evaluations tail;
    TeamBatch last(task->spec().layout, 1);
    std::copy(teams.team(5), teams.team(5) + teams.layout().total(), last.team(0));
    task->evaluator().evaluate(last, EvaluationKey{4, 5, 5}, &tail);
    EXPECT_EQ(tail.fitness[0], later.fitness[5]) << mode;
  }
}

TEST_F(TrainedRun, SpreadSampleStartsAtTheBestAndCoversTheDescriptorSpace) {
  const fs::path dir = scratch_.path() / "spread";
  ExperimentConfig cfg = hopper("per_episode");
  cfg.iterations = 4;
  train_new_run(cfg, dir.string(), {.quiet = true});
  const Checkpoint& ck = load_run(dir.string()).checkpoint;
  const auto all = stored_elites(ck);
  ASSERT_GE(all.size(), 4u);
  const auto spread = spread_stored_elites(ck, 3);
  ASSERT_EQ(spread.size(), 3u);
  EXPECT_TRUE(std::is_sorted(spread.begin(), spread.end()));
  EXPECT_NE(std::find(spread.begin(), spread.end(), best_stored_elite(ck)), spread.end());
  // The descriptor extremes of a 1-D archive are reached by farthest-point sampling.
  auto d = [&](CellIndex c) { return ck.descriptors[c]; };
  const auto [lo, hi] = std::minmax_element(all.begin(), all.end(),
                                            [&](CellIndex a, CellIndex b) { return d(a) < d(b); });
  const double best_d = d(best_stored_elite(ck));
  const CellIndex far = std::abs(d(*lo) - best_d) >= std::abs(d(*hi) - best_d) ? *lo : *hi;
  EXPECT_NE(std::find(spread.begin(), spread.end(), far), spread.end());
  EXPECT_EQ(spread_stored_elites(ck, 0), all);
  EXPECT_EQ(spread_stored_elites(ck, all.size() + 5), all);
}

TEST(TaskShape, MatchesTheBuiltTaskForEveryManyAgentPartition) {
  // The memory check's view of a task is the task's (issue 24: it once ignored partitions).
  for (const auto& [robot, partition] :
       std::vector<std::pair<std::string, std::string>>{{"manyagent_swimmer", "8x2"},
                                                        {"manyagent_swimmer", "10x2"},
                                                        {"manyagent_ant", "2x1"},
                                                        {"hopper", ""}}) {
    for (const char* method : {"single", "mixme"}) {
      ExperimentConfig cfg;
      cfg.env = robot;
      cfg.method = method;
      cfg.partition = partition;
      cfg.threads = 1;
      validate_config(&cfg);
      const TaskShape shape = task_shape(cfg);
      const auto task = make_task(cfg);
      EXPECT_EQ(shape.spec.layout, task->spec().layout) << robot << " " << partition;
      EXPECT_EQ(shape.spec.descriptor_dim, task->spec().descriptor_dim) << robot;
      EXPECT_GT(shape.spec.descriptor_dim, 0u) << robot;
      EXPECT_EQ(shape.spec.qd_offset, task->spec().qd_offset) << robot;
      EXPECT_EQ(shape.views.size(), shape.spec.layout.num_agents()) << robot;
    }
  }
}

}  // namespace
}  // namespace mixme
