#include "mixme/core/team.h"

#include <gtest/gtest.h>

#include "mixme/core/error.h"
#include "mixme/core/evaluator.h"

namespace mixme {
namespace {

TEST(TeamLayoutTest, OffsetsFollowAgentSizes) {
  TeamLayout layout({5, 3, 7});
  EXPECT_EQ(layout.num_agents(), 3u);
  EXPECT_EQ(layout.total(), 15u);
  EXPECT_EQ(layout.agent_offset(0), 0u);
  EXPECT_EQ(layout.agent_offset(1), 5u);
  EXPECT_EQ(layout.agent_offset(2), 8u);
  EXPECT_EQ(layout.agent_size(2), 7u);
}

TEST(TeamLayoutTest, RejectsEmptyTeamsAndEmptyAgents) {
  EXPECT_THROW(TeamLayout(std::vector<std::size_t>{}), InputError);
  try {
    TeamLayout({4, 0});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("agent 1"), std::string::npos);
  }
}

TEST(TeamBatchTest, TeamsAreContiguousAndAgentsAddressed) {
  TeamBatch batch(TeamLayout({2, 3}), 4);
  ASSERT_EQ(batch.data().size(), 20u);
  for (std::size_t b = 0; b < 4; ++b) {
    for (std::size_t g = 0; g < 5; ++g) batch.team(b)[g] = static_cast<Gene>(10 * b + g);
  }
  EXPECT_EQ(batch.data()[7], 12.0f);       // team 1, gene 2
  EXPECT_EQ(batch.agent(2, 1)[0], 22.0f);  // team 2, agent 1 starts at gene 2
  EXPECT_EQ(batch.team_span(3).size(), 5u);
  batch.resize(2);
  EXPECT_EQ(batch.data().size(), 10u);
  EXPECT_EQ(batch.team(1)[4], 14.0f);
}

TEST(EvaluationsTest, ResizeShapesEveryArray) {
  Evaluations e;
  e.term_names = {"forward", "control"};
  e.resize(3, 4);
  EXPECT_EQ(e.size(), 3u);
  EXPECT_EQ(e.descriptors.size(), 12u);
  EXPECT_EQ(e.terms.size(), 6u);
  EXPECT_EQ(e.length.size(), 3u);
  e.descriptor(2)[3] = 1.5;
  EXPECT_EQ(e.descriptors[11], 1.5);
}

}  // namespace
}  // namespace mixme
