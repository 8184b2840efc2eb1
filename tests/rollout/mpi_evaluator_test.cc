// In-process parts of the MPI evaluator (the 2-rank job is in extra.cmake).
#ifdef MIXME_WITH_MPI

#include "mixme/rollout/mpi_evaluator.h"

#include <gtest/gtest.h>

#include "fixture_robot.h"
#include "mixme/policy/mlp_shape.h"
#include "mixme/policy/team_policy.h"
#include "mixme/robots/factorisation.h"
#include "mixme/rollout/mpi_session.h"
#include "mixme/rollout/rollout_evaluator.h"

namespace mixme {
namespace {

TEST(MpiChunkSizeTest, GuidedChunksCoverTheBatchAndShrinkToTheMinimum) {
  for (std::size_t count : {0u, 1u, 7u, 64u, 4097u}) {
    for (int ranks : {1, 2, 3, 8}) {
      for (std::size_t min_chunk : {1u, 4u}) {
        std::size_t done = 0, previous = count, chunks = 0;
        while (done < count) {
          const std::size_t n = mpi_chunk_size(count - done, ranks, min_chunk);
          ASSERT_GT(n, 0u);
          EXPECT_LE(n, previous);  // chunks never grow
          EXPECT_GE(n, std::min(min_chunk, count - done));
          EXPECT_LE(n, std::max(min_chunk, (count - done + 4 * ranks - 1) / (4 * ranks)));
          previous = n;
          done += n;
          ++chunks;
        }
        EXPECT_EQ(done, count);
        EXPECT_EQ(mpi_chunk_size(0, ranks, min_chunk), 0u);
        if (count == 4097 && min_chunk == 1) EXPECT_GE(chunks, 4u * ranks);
      }
    }
  }
}

// Not launched by mpirun: the session is a no-op and the evaluator forwards to the local one.
TEST(MpiEvaluatorTest, WithoutMpirunItIsTheLocalEvaluator) {
  if (MpiSession::launched_by_mpi()) GTEST_SKIP() << "running under an MPI launcher";
  MpiSession session;
  EXPECT_EQ(session.rank(), 0);
  EXPECT_EQ(session.size(), 1);
  EXPECT_FALSE(session.active());
  auto robot = testing::make_fixture({0.3, 30.0});
  const auto views = agent_views(*robot, false, "");
  const std::vector<std::size_t> hidden = {8};
  RolloutEvaluator local(robot, views, RolloutOptions{50, hidden, 2, 1});
  TeamBatch teams(team_policy_layout(views, hidden), 5);
  for (std::size_t b = 0; b < 5; ++b) {
    Rng rng = Rng::stream(3, Purpose::kInitialTeams, 0, b);
    for (std::size_t i = 0; i < views.size(); ++i) {
      lecun_uniform_init(agent_mlp_shape(views[i], hidden), rng, teams.agent(b, i));
    }
  }
  MpiEvaluator mpi(local);
  EXPECT_EQ(mpi.ranks(), 1);
  Evaluations a, b;
  mpi.evaluate(teams, {4, 5, 6}, &a);
  local.evaluate(teams, {4, 5, 6}, &b);
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_EQ(a.descriptors, b.descriptors);
  EXPECT_EQ(a.env_steps, b.env_steps);
  mpi_worker_loop(local);  // returns at once without MPI
  mpi.stop();
}

}  // namespace
}  // namespace mixme

#endif  // MIXME_WITH_MPI
