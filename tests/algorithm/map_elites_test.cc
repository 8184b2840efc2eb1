#include "mixme/algorithm/map_elites.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "mixme/archive/grid.h"
#include "mixme/benchmarks/benchmark_tasks.h"
#include "mixme/core/error.h"
#include "mixme/emitter/method.h"

namespace mixme {
namespace {

std::unique_ptr<Archive> grid_archive(const TaskSpec& spec) {
  return std::make_unique<Archive>(
      std::make_unique<GridTessellation>(
          std::vector<std::size_t>(spec.descriptor_dim, kBenchmarkGridCells), spec.descriptor_low,
          spec.descriptor_high),
      spec.layout);
}

VariationParams pyribs_isoline() {
  VariationParams p;
  p.iso_sigma = 0.01;
  p.line_sigma = 0.2;
  return p;
}

void expect_same_archive(const Archive& a, const Archive& b) {
  ASSERT_EQ(a.num_cells(), b.num_cells());
  ASSERT_EQ(a.filled_cells(), b.filled_cells());
  const std::size_t genes = a.layout().total();
  for (CellIndex c : a.filled_cells()) {
    ASSERT_EQ(std::memcmp(a.team(c), b.team(c), genes * sizeof(Gene)), 0) << "cell " << c;
    const double fa = a.fitness(c), fb = b.fitness(c);
    ASSERT_EQ(std::memcmp(&fa, &fb, sizeof(double)), 0) << "cell " << c;
  }
}

MapElites make_loop(const Task& task, Proportions mix, std::uint64_t seed, std::size_t batch) {
  return MapElites(task, grid_archive(task.spec()), Emitter(pyribs_isoline(), mix),
                   MapElitesOptions{.seed = seed, .batch_size = batch});
}

TEST(MapElites, SeededRunRepeatsBitForBit) {
  for (Method method : {Method::kSingle, Method::kMixMe}) {
    auto task = make_benchmark_task(
        "sphere", {.dimension = 20, .num_agents = method == Method::kMixMe ? 4u : 1u});
    auto first = make_loop(*task, default_proportions(method), 42, 64);
    auto second = make_loop(*task, default_proportions(method), 42, 64);
    auto other = make_loop(*task, default_proportions(method), 43, 64);
    first.step(task->evaluator());   // the initial batch
    second.step(task->evaluator());  // the initial batch
    other.step(task->evaluator());   // the initial batch
    for (int i = 0; i < 30; ++i) {
      first.step(task->evaluator());
      second.step(task->evaluator());
      other.step(task->evaluator());
    }
    expect_same_archive(first.archive(), second.archive());
    EXPECT_NE(first.archive().stats(0).qd_score, other.archive().stats(0).qd_score);
  }
}

TEST(MapElites, MetricsCountEvaluationsAndOperators) {
  auto task = make_benchmark_task("sphere", {.dimension = 12, .num_agents = 3});
  MapElites loop(*task, grid_archive(task->spec()),
                 Emitter(pyribs_isoline(), default_proportions(Method::kMixMe)),
                 {.seed = 1, .batch_size = 30, .initial_batch_size = 50});
  const auto init = loop.step(task->evaluator());  // the initial batch
  EXPECT_EQ(init.iteration, 0u);
  EXPECT_EQ(init.counters.evaluations, 50u);
  EXPECT_EQ(init.emitted, (std::array<std::uint64_t, kMaxOperators>{}));
  EXPECT_EQ(init.added_total, init.stats.num_elites);  // all initial additions are new cells
  std::size_t elites = init.stats.num_elites;
  for (std::uint64_t it = 1; it <= 5; ++it) {
    const auto m = loop.step(task->evaluator());
    EXPECT_EQ(m.iteration, it);
    EXPECT_EQ(loop.iteration(), it);
    EXPECT_EQ(m.counters.evaluations, 50 + 30 * it);
    EXPECT_EQ(m.emitted, (std::array<std::uint64_t, kMaxOperators>{10, 10, 10, 0, 0}));
    EXPECT_EQ(m.added[0] + m.added[1] + m.added[2], m.added_total);
    EXPECT_GE(m.added_total, m.stats.num_elites - elites);  // new cells are additions
    for (std::size_t k = 0; k < kNumOperators; ++k) EXPECT_LE(m.added[k], m.emitted[k]);
    EXPECT_NEAR(m.stats.coverage, m.stats.num_elites / 10000.0, 1e-15);
    elites = m.stats.num_elites;
  }
}

TEST(MapElites, ResumeEqualsAnUninterruptedRun) {
  auto task = make_benchmark_task("sphere", {.dimension = 16, .num_agents = 2});
  const auto mix = default_proportions(Method::kMixMe);
  auto full = make_loop(*task, mix, 7, 40);
  full.step(task->evaluator());  // the initial batch
  for (int i = 0; i < 10; ++i) full.step(task->evaluator());
  // Checkpoint: copy archive cells, iteration and counters into a fresh loop.
  auto resumed = make_loop(*task, mix, 7, 40);
  const Archive& src = full.archive();
  for (CellIndex c : src.filled_cells()) {
    resumed.mutable_archive().set_cell(c, src.fitness(c), src.descriptor(c), src.team(c));
  }
  resumed.restore(full.iteration(), full.counters());
  for (int i = 0; i < 10; ++i) {
    const auto a = full.step(task->evaluator());
    const auto b = resumed.step(task->evaluator());
    EXPECT_EQ(a.iteration, b.iteration);
    EXPECT_EQ(a.counters.evaluations, b.counters.evaluations);
  }
  // Same cells and genes (insertion order may differ after restore).
  ASSERT_EQ(full.archive().num_filled(), resumed.archive().num_filled());
  for (CellIndex c : full.archive().filled_cells()) {
    ASSERT_TRUE(resumed.archive().filled(c));
    ASSERT_EQ(full.archive().fitness(c), resumed.archive().fitness(c));
  }
}

TEST(MapElites, AskTellMatchesStep) {
  auto task = make_benchmark_task("rastrigin", {.dimension = 10});
  const Proportions mix = default_proportions(Method::kNaive);
  auto stepped = make_loop(*task, mix, 3, 25);
  auto manual = make_loop(*task, mix, 3, 25);
  Evaluations evals;
  for (int i = 0; i < 9; ++i) {  // the initial batch, then 8 iterations
    const IterationMetrics a = stepped.step(task->evaluator());
    const TeamBatch& batch = manual.ask();
    EXPECT_TRUE(manual.pending());
    const EvaluationKey key = manual.evaluation_key();
    EXPECT_EQ(key.iteration, static_cast<std::uint64_t>(i));
    task->evaluator().evaluate(batch, key, &evals);
    const IterationMetrics b = manual.tell(evals);
    EXPECT_FALSE(manual.pending());
    EXPECT_EQ(a.iteration, b.iteration);
    EXPECT_EQ(a.counters.evaluations, b.counters.evaluations);
  }
  expect_same_archive(stepped.archive(), manual.archive());
}

TEST(MapElites, FirstAskIsTheTasksInitialTeams) {
  auto task = make_benchmark_task("sphere", {.dimension = 8, .num_agents = 2});
  MapElites loop(*task, grid_archive(task->spec()),
                 Emitter(pyribs_isoline(), default_proportions(Method::kMixMe)),
                 {.seed = 11, .batch_size = 5, .initial_batch_size = 7});
  EXPECT_FALSE(loop.initialised());
  TeamBatch expected(task->spec().layout, 7);
  task->initialise(&expected, 11);
  const TeamBatch& first = loop.ask();
  ASSERT_EQ(first.size(), 7u);
  EXPECT_TRUE(std::equal(first.data().begin(), first.data().end(), expected.data().begin()));
  EXPECT_EQ(loop.ask().size(), 7u);  // asking again draws the same batch
  Evaluations evals;
  task->evaluator().evaluate(first, loop.evaluation_key(), &evals);
  const IterationMetrics m = loop.tell(evals);
  EXPECT_TRUE(loop.initialised());
  EXPECT_EQ(m.iteration, 0u);
  EXPECT_EQ(loop.iteration(), 0u);
  EXPECT_EQ(loop.ask().size(), 5u);  // offspring of iteration 1
  EXPECT_EQ(loop.evaluation_key().iteration, 1u);
}

TEST(MapElites, MisuseIsReported) {
  auto task = make_benchmark_task("sphere", {.dimension = 10});
  auto loop = make_loop(*task, {1, 1, 0}, 0, 10);
  Evaluations evals;
  EXPECT_THROW(loop.tell(evals), std::logic_error);  // no ask, before the initial batch
  loop.step(task->evaluator());
  EXPECT_THROW(loop.tell(evals), std::logic_error);  // no ask
  loop.ask();
  evals.resize(3, 2);
  EXPECT_THROW(loop.tell(evals), std::logic_error);  // wrong size
  // Crossover on a one-agent task is rejected when the loop is built.
  EXPECT_THROW(make_loop(*task, default_proportions(Method::kMixMe), 0, 10), InputError);
  // batch_size 0 breaks the contract (the config reports it to users: config_test.cc).
  EXPECT_THROW(make_loop(*task, {1, 1, 0}, 0, 0), std::invalid_argument);
}

// Uniform samples in [-5.12, 5.12]^n inserted into the same archive.
ArchiveStats random_search(Task& task, std::size_t evaluations, std::size_t batch) {
  auto archive = grid_archive(task.spec());
  TeamBatch teams(task.spec().layout, batch);
  Evaluations evals;
  std::vector<AddOutcome> outcomes;
  for (std::size_t done = 0, round = 0; done < evaluations; done += batch, ++round) {
    for (std::size_t b = 0; b < batch; ++b) {
      Rng rng = Rng::stream(99, Purpose::kTask, round, b);
      for (Gene& g : teams.team_span(b)) g = static_cast<Gene>(rng.uniform(-5.12, 5.12));
    }
    task.evaluator().evaluate(teams, {}, &evals);
    archive->add(teams, evals, &outcomes);
  }
  return archive->stats(task.spec().qd_offset);
}

TEST(MapElites, BeatsRandomSearchOnSphere) {
  auto task = make_benchmark_task("sphere");  // 100-D, 100 x 100 grid over [-256, 256]^2
  const std::size_t batch = 555, iterations = 1000;
  auto loop = make_loop(*task, {0, 1, 0}, 5, batch);  // isoline, pyribs' sigmas
  loop.step(task->evaluator());                       // the initial batch
  IterationMetrics m;
  for (std::size_t i = 0; i < iterations; ++i) m = loop.step(task->evaluator());
  const ArchiveStats random = random_search(*task, m.counters.evaluations, batch);
  EXPECT_GT(m.stats.qd_score, 1.4 * random.qd_score);   // seeds 1-5: 1.63x-1.83x
  EXPECT_GT(m.stats.coverage, 1.25 * random.coverage);  // seeds 1-5: 1.47x-1.67x
  EXPECT_GT(m.stats.max_fitness, random.max_fitness);
  RecordProperty("map_elites_qd", std::to_string(m.stats.qd_score));
  RecordProperty("random_qd", std::to_string(random.qd_score));
  std::printf(
      "evaluations %llu: MAP-Elites qd %.1f coverage %.4f max %.2f | random qd %.1f "
      "coverage %.4f max %.2f\n",
      static_cast<unsigned long long>(m.counters.evaluations), m.stats.qd_score, m.stats.coverage,
      m.stats.max_fitness, random.qd_score, random.coverage, random.max_fitness);
}

TEST(MapElites, MixMeRunsOnArmAndUsesCrossover) {
  auto task = make_benchmark_task("arm", {.num_agents = 3});
  VariationParams p = pyribs_isoline();
  p.gene_low = -3.14159;
  p.gene_high = 3.14159;
  MapElites loop(*task, grid_archive(task->spec()), Emitter(p, default_proportions(Method::kMixMe)),
                 {.seed = 2, .batch_size = 90});
  loop.step(task->evaluator());  // the initial batch
  std::array<std::uint64_t, kMaxOperators> added{};
  IterationMetrics m;
  for (int i = 0; i < 50; ++i) {
    m = loop.step(task->evaluator());
    for (std::size_t k = 0; k < kNumOperators; ++k) added[k] += m.added[k];
  }
  for (std::size_t k = 0; k < 3; ++k) EXPECT_GT(added[k], 0u) << k;  // the mixme preset's three
  EXPECT_GT(m.stats.qd_score, 0.0);
  EXPECT_LE(m.stats.max_fitness, 0.0);
}

}  // namespace
}  // namespace mixme
