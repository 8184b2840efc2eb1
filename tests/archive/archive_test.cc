#include "mixme/archive/archive.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <vector>

#include "../support/allocation_counter.h"  // counts this program's operator new calls
#include "mixme/archive/cvt.h"
#include "mixme/archive/grid.h"

namespace mixme {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// 1-D grid of 10 cells over [0, 1): descriptor 0.05 -> cell 0, 0.15 -> cell 1, ...
std::unique_ptr<Archive> make_archive() {
  return std::make_unique<Archive>(
      std::make_unique<GridTessellation>(std::vector<std::size_t>{10}, std::vector<double>{0.0},
                                         std::vector<double>{1.0}),
      TeamLayout({2, 1}));
}

// A batch whose team b has genes (b, b + 0.5, -b) and the given fitness and 1-D descriptor.
struct Batch {
  TeamBatch teams;
  Evaluations evals;
  Batch(const std::vector<double>& fitness, const std::vector<double>& descriptor)
      : teams(TeamLayout({2, 1}), fitness.size()) {
    evals.resize(fitness.size(), 1);
    for (std::size_t b = 0; b < fitness.size(); ++b) {
      evals.fitness[b] = fitness[b];
      evals.descriptors[b] = descriptor[b];
      Gene* g = teams.team(b);
      g[0] = static_cast<Gene>(b);
      g[1] = static_cast<Gene>(b + 0.5);
      g[2] = -static_cast<Gene>(b);
    }
  }
};

TEST(ArchiveTest, StartsEmpty) {
  auto archive = make_archive();
  EXPECT_EQ(archive->num_cells(), 10u);
  EXPECT_EQ(archive->descriptor_dim(), 1u);
  EXPECT_EQ(archive->num_filled(), 0u);
  for (CellIndex c = 0; c < 10; ++c) EXPECT_FALSE(archive->filled(c));
}

TEST(ArchiveTest, TwoOffspringInOneCellKeepTheBetter) {
  auto archive = make_archive();
  Batch batch({1.0, 3.0}, {0.31, 0.35});
  std::vector<AddOutcome> out;
  archive->add(batch.teams, batch.evals, &out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].cell, 3);
  EXPECT_EQ(out[0].status, AddStatus::kDiscarded);
  EXPECT_EQ(out[1].cell, 3);
  EXPECT_EQ(out[1].status, AddStatus::kNew);
  EXPECT_EQ(archive->num_filled(), 1u);
  EXPECT_EQ(archive->fitness(3), 3.0);
  EXPECT_EQ(archive->descriptor(3)[0], 0.35);
  EXPECT_EQ(archive->team(3)[0], 1.0f);
  EXPECT_EQ(archive->team(3)[1], 1.5f);
  EXPECT_EQ(archive->team(3)[2], -1.0f);
}

TEST(ArchiveTest, TieWithinBatchKeepsTheEarliest) {
  auto archive = make_archive();
  Batch batch({2.0, 2.0, 2.0}, {0.51, 0.52, 0.53});
  std::vector<AddOutcome> out;
  archive->add(batch.teams, batch.evals, &out);
  EXPECT_EQ(out[0].status, AddStatus::kNew);
  EXPECT_EQ(out[1].status, AddStatus::kDiscarded);
  EXPECT_EQ(out[2].status, AddStatus::kDiscarded);
  EXPECT_EQ(archive->team(5)[0], 0.0f);
  EXPECT_EQ(archive->descriptor(5)[0], 0.51);
}

TEST(ArchiveTest, TieWithIncumbentDoesNotReplace) {
  auto archive = make_archive();
  Batch first({2.0}, {0.51});
  std::vector<AddOutcome> out;
  archive->add(first.teams, first.evals, &out);
  Batch second({5.0, 2.0}, {0.95, 0.55});  // offspring 1 ties the incumbent of cell 5
  second.teams.team(1)[0] = 42.0f;
  archive->add(second.teams, second.evals, &out);
  EXPECT_EQ(out[0].status, AddStatus::kNew);
  EXPECT_EQ(out[1].status, AddStatus::kDiscarded);
  EXPECT_EQ(out[1].cell, 5);
  EXPECT_EQ(archive->team(5)[0], 0.0f);
  EXPECT_EQ(archive->descriptor(5)[0], 0.51);
}

TEST(ArchiveTest, StatusesNewImprovedDiscarded) {
  auto archive = make_archive();
  std::vector<AddOutcome> out;
  Batch first({1.0, 1.0}, {0.05, 0.15});
  archive->add(first.teams, first.evals, &out);
  // cell 0 improved, cell 1 worse, cell 2 new, cell 0 again but worse than batch-mate 0.
  Batch second({4.0, 0.5, -7.0, 3.0}, {0.01, 0.19, 0.25, 0.02});
  archive->add(second.teams, second.evals, &out);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0].status, AddStatus::kImproved);
  EXPECT_EQ(out[1].status, AddStatus::kDiscarded);
  EXPECT_EQ(out[2].status, AddStatus::kNew);
  EXPECT_EQ(out[3].status, AddStatus::kDiscarded);
  EXPECT_EQ(out[0].cell, 0);
  EXPECT_EQ(out[1].cell, 1);
  EXPECT_EQ(out[2].cell, 2);
  EXPECT_EQ(out[3].cell, 0);
  EXPECT_EQ(archive->fitness(0), 4.0);
  EXPECT_EQ(archive->fitness(1), 1.0);
  EXPECT_EQ(archive->fitness(2), -7.0);  // any finite fitness beats an empty cell
  EXPECT_EQ(archive->num_filled(), 3u);
}

TEST(ArchiveTest, LaterBetterBatchMateWinsOverEarlierWorse) {
  auto archive = make_archive();
  std::vector<AddOutcome> out;
  Batch batch({1.0, 2.0, 1.5}, {0.71, 0.72, 0.73});
  archive->add(batch.teams, batch.evals, &out);
  EXPECT_EQ(out[0].status, AddStatus::kDiscarded);
  EXPECT_EQ(out[1].status, AddStatus::kNew);
  EXPECT_EQ(out[2].status, AddStatus::kDiscarded);
  EXPECT_EQ(archive->team(7)[0], 1.0f);
}

TEST(ArchiveTest, NonFiniteFitnessOrDescriptorIsDiscarded) {
  auto archive = make_archive();
  std::vector<AddOutcome> out;
  // NaN fitness must not win the cell over a finite batch-mate either.
  Batch batch({kNaN, kInf, -kInf, 1.0, 2.0, 0.5}, {0.45, 0.45, 0.45, kNaN, kInf, 0.45});
  archive->add(batch.teams, batch.evals, &out);
  for (int b = 0; b < 5; ++b) {
    EXPECT_EQ(out[b].status, AddStatus::kDiscarded) << b;
    EXPECT_EQ(out[b].cell, -1) << b;
  }
  EXPECT_EQ(out[5].status, AddStatus::kNew);
  EXPECT_EQ(out[5].cell, 4);
  EXPECT_EQ(archive->num_filled(), 1u);
  EXPECT_EQ(archive->fitness(4), 0.5);
}

TEST(ArchiveTest, OutOfBoundsDescriptorGoesToEdgeCell) {
  auto archive = make_archive();
  std::vector<AddOutcome> out;
  Batch batch({1.0, 1.0}, {-3.0, 7.0});
  archive->add(batch.teams, batch.evals, &out);
  EXPECT_EQ(out[0].cell, 0);
  EXPECT_EQ(out[1].cell, 9);
}

TEST(ArchiveTest, FilledCellsKeepInsertionOrder) {
  auto archive = make_archive();
  std::vector<AddOutcome> out;
  Batch first({1.0, 1.0}, {0.75, 0.25});
  archive->add(first.teams, first.evals, &out);
  Batch second({1.0, 9.0}, {0.55, 0.25});
  archive->add(second.teams, second.evals, &out);
  EXPECT_EQ(archive->filled_cells(), (std::vector<CellIndex>{7, 2, 5}));
}

TEST(ArchiveTest, EmptyBatchAndMismatchedInputs) {
  auto archive = make_archive();
  std::vector<AddOutcome> out(3);
  Batch empty({}, {});
  archive->add(empty.teams, empty.evals, &out);
  EXPECT_TRUE(out.empty());
  Batch batch({1.0}, {0.5});
  batch.evals.resize(2, 1);
  EXPECT_THROW(archive->add(batch.teams, batch.evals, &out), std::invalid_argument);
  TeamBatch other(TeamLayout({3}), 1);
  Evaluations evals;
  evals.resize(1, 1);
  EXPECT_THROW(archive->add(other, evals, &out), std::invalid_argument);
}

TEST(ArchiveTest, StatsMatchDefinitionsOnHandBuiltArchive) {
  auto archive = make_archive();
  const ArchiveStats empty = archive->stats(10.0);
  EXPECT_EQ(empty.num_elites, 0u);
  EXPECT_EQ(empty.coverage, 0.0);
  EXPECT_EQ(empty.qd_score, 0.0);
  EXPECT_EQ(empty.qd_score_raw, 0.0);
  EXPECT_EQ(empty.max_fitness, 0.0);
  EXPECT_EQ(empty.mean_fitness, 0.0);

  const Gene genes[3] = {1.0f, 2.0f, 3.0f};
  const double d[1] = {0.5};
  archive->set_cell(1, -2.0, d, genes);
  archive->set_cell(4, 3.0, d, genes);
  archive->set_cell(8, 5.5, d, genes);
  archive->set_cell(4, 1.0, d, genes);  // overwrite: still three elites
  const ArchiveStats s = archive->stats(10.0);
  EXPECT_EQ(s.num_elites, 3u);
  EXPECT_DOUBLE_EQ(s.coverage, 0.3);
  EXPECT_DOUBLE_EQ(s.qd_score_raw, -2.0 + 1.0 + 5.5);
  EXPECT_DOUBLE_EQ(s.qd_score, (-2.0 + 10.0) + (1.0 + 10.0) + (5.5 + 10.0));
  EXPECT_DOUBLE_EQ(s.max_fitness, 5.5);
  EXPECT_DOUBLE_EQ(s.mean_fitness, (-2.0 + 1.0 + 5.5) / 3.0);
  EXPECT_EQ(archive->team(8)[2], 3.0f);
  EXPECT_EQ(archive->filled_cells(), (std::vector<CellIndex>{1, 4, 8}));

  archive->clear();
  EXPECT_EQ(archive->num_filled(), 0u);
  EXPECT_FALSE(archive->filled(4));
  // A cleared cell is empty again: any finite fitness is new.
  Batch batch({-100.0}, {0.45});
  std::vector<AddOutcome> out;
  archive->add(batch.teams, batch.evals, &out);
  EXPECT_EQ(out[0].status, AddStatus::kNew);
}

TEST(ArchiveTest, SetCellRejectsBadInput) {
  auto archive = make_archive();
  const Gene genes[3] = {};
  const double d[1] = {0.5};
  EXPECT_THROW(archive->set_cell(10, 1.0, d, genes), std::out_of_range);
  EXPECT_THROW(archive->set_cell(-1, 1.0, d, genes), std::out_of_range);
  EXPECT_THROW(archive->set_cell(0, kNaN, d, genes), std::invalid_argument);
}

TEST(ArchiveTest, AddAndStatsDoNotAllocateAfterTheFirstCall) {
  const auto centroids = compute_cvt_centroids(256, 2, {0.0, 0.0}, {1.0, 1.0}, 2000, 1);
  Archive archive(std::make_unique<CvtTessellation>(centroids, 2), TeamLayout({8, 8}));
  TeamBatch teams(TeamLayout({8, 8}), 512);
  Evaluations evals;
  evals.resize(512, 2);
  std::vector<AddOutcome> out;
  for (int round = 0; round < 3; ++round) {
    Rng rng = Rng::stream(3, Purpose::kTask, static_cast<std::uint64_t>(round));
    for (double& d : evals.descriptors) d = rng.uniform();
    for (double& f : evals.fitness) f = rng.uniform();
    const long before = test_support::allocations();
    archive.add(teams, evals, &out);
    const ArchiveStats s = archive.stats(0.0);
    if (round > 0) EXPECT_EQ(test_support::allocations(), before) << "round " << round;
    EXPECT_GT(s.num_elites, 0u);
  }
}

TEST(ArchiveTest, SampleIsUniformOverFilledCells) {
  auto archive = std::make_unique<Archive>(
      std::make_unique<GridTessellation>(std::vector<std::size_t>{100}, std::vector<double>{0.0},
                                         std::vector<double>{1.0}),
      TeamLayout({1}));
  const Gene gene[1] = {0.0f};
  const double d[1] = {0.0};
  std::vector<CellIndex> cells;
  for (CellIndex c = 3; c < 100; c += 5) cells.push_back(c);  // 20 cells
  for (CellIndex c : cells) archive->set_cell(c, 1.0, d, gene);
  std::vector<int> counts(100, 0);
  const int draws = 200000;
  for (int i = 0; i < draws; ++i) {
    Rng rng = Rng::stream(7, Purpose::kParents, 0, static_cast<std::uint64_t>(i));
    const CellIndex c = archive->sample(rng);
    ASSERT_TRUE(archive->filled(c));
    ++counts[c];
  }
  const double expected = static_cast<double>(draws) / cells.size();
  double chi_square = 0.0;
  for (CellIndex c : cells) {
    chi_square += (counts[c] - expected) * (counts[c] - expected) / expected;
  }
  // 19 degrees of freedom: P(chi^2 > 43.8) = 0.001.
  EXPECT_LT(chi_square, 43.8);
}

}  // namespace
}  // namespace mixme
