// PGA-ME runs end to end (pga/, methods pga-*): resume with a full replay buffer, thread-count
// invariance, the memory estimate, and the refusals.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <string>

#include "../pga/pga_run_config.h"
#include "../support/common_test_names.h"
#include "../support/run_fixtures.h"
#include "../support/unique_temp_dir.h"
#include "mixme/core/error.h"
#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/experiment.h"
#include "mixme/experiment/memory_budget.h"
#include "mixme/experiment/train.h"
#include "mixme/pga/pga_learner.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;
using test_support::pga_config;

fs::path fresh_dir(const std::string& name) { return test_support::fresh_subdir("pga_run", name); }

TEST(PgaRun, ResumeWithAFullReplayBufferEqualsUninterruptedBitForBit) {
  const fs::path whole = fresh_dir("whole");
  const fs::path parts = fresh_dir("parts");
  ASSERT_EQ(train_new_run(pga_config("pga-mixme", 3), whole.string(), {.quiet = true}).status,
            RunStatus::kFinished);
  train_new_run(pga_config("pga-mixme", 1), parts.string(), {.quiet = true});
  resume_run(parts.string(), {"iterations=3"}, {.quiet = true});
  test_support::expect_same_run(whole, parts);
  // The buffer was full (and overwriting) at the resume point and at the end.
  const Checkpoint ckpt = read_checkpoint((parts / "checkpoint.h5").string());
  ASSERT_FALSE(ckpt.gradient_state.empty());
  const Experiment exp = restore_experiment(ckpt, config_from_yaml(ckpt.config_yaml, "checkpoint"));
  const auto* learner = dynamic_cast<const PgaLearner*>(exp.algorithm->gradient_learner());
  ASSERT_NE(learner, nullptr);
  EXPECT_EQ(learner->buffer().size(), 300u);
  EXPECT_GT(learner->buffer().inserted(), 600u);
  EXPECT_EQ(learner->td3().critic_steps(), 4u * 6u);  // iterations 0..3
  EXPECT_THAT(read_text(whole / "metrics.csv"), HasSubstr("emitted_pg"));
}

TEST(PgaRun, ResultsDoNotDependOnTheThreadCount) {
  const fs::path one = fresh_dir("one");
  const fs::path two = fresh_dir("two");
  ExperimentConfig a = pga_config("pga-naive", 2, 1), b = pga_config("pga-naive", 2, 3);
  train_new_run(a, one.string(), {.quiet = true});
  train_new_run(b, two.string(), {.quiet = true});
  const Checkpoint ca = read_checkpoint((one / "checkpoint.h5").string());
  const Checkpoint cb = read_checkpoint((two / "checkpoint.h5").string());
  test_support::expect_same_archive(ca, cb);
  EXPECT_TRUE(ca.gradient_state == cb.gradient_state);
}

TEST(PgaRun, GradientOffspringMoveUpTheCriticFromTheirParentsAndTheActorIsInjected) {
  Experiment exp = build_experiment(pga_config("pga-single", 1));
  MapElites& me = *exp.algorithm;
  me.step(exp.task->evaluator());
  const TeamBatch& batch = me.ask();
  const auto& ops = me.emitter().split(batch.size());
  // Slots in table order: isoline 4, pg 4 (the first of them the greedy actor).
  const Operator pg = parse_operator("pg");
  ASSERT_EQ(ops[pg], 4u);
  const auto* learner = dynamic_cast<const PgaLearner*>(me.gradient_learner());
  const std::size_t first_pg = 4;
  const Gene* actor = batch.team(first_pg);
  EXPECT_TRUE(std::equal(learner->td3().actor().begin(), learner->td3().actor().end(), actor));
  // Every other pg child differs from every archived team (it moved), and moved up the
  // critic: its mean Q1 over the whole buffer beats its parent's (drawn as every operator's,
  // from stream (seed, kParents, iteration, slot)).
  Td3& td3 = const_cast<PgaLearner*>(learner)->td3();
  std::vector<std::size_t> rows(learner->buffer().size());
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i] = i;
  for (std::size_t b = first_pg + 1; b < batch.size(); ++b) {
    for (CellIndex c : me.archive().filled_cells()) {
      EXPECT_FALSE(
          std::equal(batch.team(b), batch.team(b) + batch.layout().total(), me.archive().team(c)));
    }
    Rng parent_rng = Rng::stream(exp.config.seed, Purpose::kParents, 1, b);
    const Gene* parent = me.archive().team(me.archive().sample(parent_rng));
    EXPECT_GT(td3.mean_q1(learner->buffer(), rows, batch.team(b)),
              td3.mean_q1(learner->buffer(), rows, parent))
        << "slot " << b;
  }
}

TEST(PgaRun, TellWithoutTransitionsIsRefusedAndChangesNothing) {
  Experiment exp = build_experiment(pga_config("pga-naive", 1));
  MapElites& me = *exp.algorithm;
  const TeamBatch& batch = me.ask();
  Evaluations evals;
  exp.task->evaluator().evaluate(batch, me.evaluation_key(), &evals);  // no transitions asked
  EXPECT_THROW(me.tell(evals), InputError);
  EXPECT_EQ(me.archive().num_filled(), 0u);
  EXPECT_TRUE(me.pending());
}

TEST(PgaRun, MemoryEstimateCountsTheFullReplayBuffer) {
  ExperimentConfig cfg = pga_config("pga-naive", 1);
  cfg.variation.td3_buffer = 1e6;
  const MemoryEstimate e = estimate_memory(cfg);
  // Hopper: state 11 floats; every agent's observation together; 3 actions.
  EXPECT_GT(e.gradients, 1'000'000ull * (2 * 11 + 3 + 3) * 4);
  EXPECT_THAT(e.breakdown(), HasSubstr("replay buffer"));
  ExperimentConfig plain = cfg;
  plain.method = "naive";
  plain.mix.fill(std::numeric_limits<double>::quiet_NaN());
  validate_config(&plain);
  EXPECT_EQ(estimate_memory(plain).gradients, 0u);
}

TEST(PgaRun, ConfigRefusesGradientsWithoutARobotAndFractionalCounts) {
  ExperimentConfig sphere;
  sphere.task = "sphere";
  sphere.method = "pga-naive";
  EXPECT_THAT(error_of([&] { validate_config(&sphere); }),
              AllOf(HasSubstr("mix.pg"), HasSubstr("hopper")));
  ExperimentConfig frac;
  frac.env = "hopper";
  frac.method = "pga-mixme";
  frac.variation.pg_steps = 2.5;
  EXPECT_THAT(error_of([&] { validate_config(&frac); }), HasSubstr("pg.steps"));
}

}  // namespace
}  // namespace mixme
