#include "mixme/study/sweep.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../support/common_test_names.h"
#include "../support/run_fixtures.h"
#include "../support/unique_temp_dir.h"
#include "mixme/core/error.h"
#include "mixme/experiment/reevaluate.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;

TEST(SweepTest, SeedsAreACountOrAList) {
  EXPECT_THAT(parse_seeds("3"), ElementsAre(1, 2, 3));
  EXPECT_THAT(parse_seeds("4,7,9"), ElementsAre(4, 7, 9));
  EXPECT_THAT(parse_seeds("0,1"), ElementsAre(0, 1));
  EXPECT_THROW(parse_seeds("0"), InputError);
  EXPECT_THROW(parse_seeds("a"), InputError);
  EXPECT_THROW(parse_seeds("2,2"), InputError);
}

TEST(SweepTest, AxesExpandToTheirProduct) {
  const auto iso = parse_sweep_axis("iso_sigma=0.001,0.01");
  const auto hidden = parse_sweep_axis("policy.hidden=16x16,64x64,8");
  const auto points = sweep_points({iso, hidden});
  ASSERT_EQ(points.size(), 6u);
  EXPECT_THAT(points[0].assignments, ElementsAre("iso_sigma=0.001", "policy.hidden=16,16"));
  EXPECT_EQ(points[0].name, "iso_sigma_0.001-policy.hidden_16x16");
  EXPECT_THAT(points[5].assignments, ElementsAre("iso_sigma=0.01", "policy.hidden=8"));
  EXPECT_THROW(parse_sweep_axis("isosigma=1"), InputError);
  EXPECT_THROW(parse_sweep_axis("eta=8,fast"), InputError);
  EXPECT_THROW(parse_sweep_axis("eta"), InputError);
}

TEST(SweepTest, RanksByMeanFinalQdScore) {
  const test_support::UniqueTempDir scratch("sweep_test");
  const fs::path dir = scratch.path() / "sweep";
  ExperimentConfig base;
  base.task = "sphere";
  base.dimension = 10;
  base.iterations = 3;
  base.batch_size = 16;
  base.archive_grid_shape = {10, 10};
  validate_config(&base);
  const std::vector<SweepAxis> axes = {parse_sweep_axis("line_sigma=0,0.5")};
  const auto results = run_sweep(base, axes, {1, 2}, dir.string(), {.quiet = true});
  ASSERT_EQ(results.size(), 2u);
  EXPECT_GE(results[0].mean_qd_score, results[1].mean_qd_score);
  for (const auto& r : results) {
    ASSERT_EQ(r.runs.size(), 2u);
    EXPECT_DOUBLE_EQ(r.mean_qd_score, 0.5 * (r.runs[0].stats.qd_score + r.runs[1].stats.qd_score));
    EXPECT_TRUE(fs::exists(dir / r.point.name / "seed_2" / "checkpoint.h5"));
  }
  const std::string csv = sweep_csv(axes, results);
  EXPECT_THAT(csv, HasSubstr("rank,line_sigma,mean_qd_score,std_qd_score"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);

  // A second call reuses the finished runs; a different base config is refused.
  const auto again = run_sweep(base, axes, {1, 2}, dir.string(), {.quiet = true});
  EXPECT_EQ(again[0].mean_qd_score, results[0].mean_qd_score);
  ExperimentConfig other = base;
  other.batch_size = 8;
  EXPECT_THROW(run_sweep(other, axes, {1}, dir.string(), {.quiet = true}), InputError);
}

TEST(ReevaluateTest, SampleStatsTreatDivergenceAsFailure) {
  const SampleStats s = sample_stats({3, 1, 2, 4});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 4);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));
  const SampleStats d = sample_stats({5, NAN, 7});
  EXPECT_DOUBLE_EQ(d.median, 5);
  EXPECT_EQ(d.min, -INFINITY);
}

TEST(ReevaluateTest, DefaultMultipliersFollowThePaper) {
  const auto g = default_multipliers("gravity");
  ASSERT_EQ(g.size(), 10u);
  EXPECT_DOUBLE_EQ(g.front(), 0.25);
  EXPECT_DOUBLE_EQ(g.back(), 4.75);
  const auto l = default_multipliers("leg");
  EXPECT_DOUBLE_EQ(l.front(), 0.0);
  EXPECT_DOUBLE_EQ(l.back(), 4.5);
  EXPECT_THROW(default_multipliers("wind"), InputError);
  EXPECT_EQ(make_perturbation("gravity", 2).gravity, 2.0);
  EXPECT_EQ(make_perturbation("leg", 0).leg_strength, 0.0);
  EXPECT_THROW(make_perturbation("leg", -1), InputError);
}

TEST(ReevaluateTest, GeneraliseTakesTheMaxOfPerEliteMedians) {
  const test_support::UniqueTempDir scratch("generalise_test");
  const fs::path dir = scratch.path() / "run";
  const ExperimentConfig cfg = test_support::small_hopper_config(1, 30, 8, 200);
  train_new_run(cfg, dir.string(), {.quiet = true});
  const StoredRun run = load_run(dir.string());
  const auto cells = stored_elites(run.checkpoint);
  ASSERT_FALSE(cells.empty());

  const auto rows = generalise(run, "gravity", {1.0, 3.0}, 3, 9);
  ASSERT_EQ(rows.size(), 2u);
  const auto evals = evaluate_elites(run, cells, 3, 9, make_perturbation("gravity", 3.0));
  double best = -INFINITY;
  for (const auto& e : evals) best = std::max(best, e.fitness.median);
  EXPECT_EQ(rows[1].max_median_fitness, best);  // same episodes, same numbers
  EXPECT_EQ(rows[1].num_elites, cells.size());
  EXPECT_NE(rows[0].max_median_fitness, rows[1].max_median_fitness);
  // Re-evaluation is deterministic in the seed.
  const auto a = evaluate_elites(run, {cells[0]}, 4, 1);
  const auto b = evaluate_elites(run, {cells[0]}, 4, 1);
  EXPECT_EQ(a[0].fitness.mean, b[0].fitness.mean);
  EXPECT_THROW(evaluate_elites(run, {static_cast<CellIndex>(run.checkpoint.num_cells)}, 1, 1),
               InputError);
}

}  // namespace
}  // namespace mixme
