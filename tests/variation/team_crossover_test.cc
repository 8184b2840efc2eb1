#include "mixme/variation/team_crossover.h"

#include <gtest/gtest.h>

#include <vector>

namespace mixme {
namespace {

TEST(TeamCrossover, OffspringAgentIComesFromParentI) {
  const TeamLayout layout({3, 5, 2});
  const std::size_t n = layout.total();
  // Parent p holds genes 100 p + gene index, so every gene says where it came from.
  std::vector<std::vector<Gene>> teams(3, std::vector<Gene>(n));
  for (std::size_t p = 0; p < 3; ++p) {
    for (std::size_t g = 0; g < n; ++g) teams[p][g] = static_cast<Gene>(100 * p + g);
  }
  const std::vector<const Gene*> parents = {teams[2].data(), teams[0].data(), teams[1].data()};
  std::vector<Gene> child(n, -1.0f);
  team_crossover(layout, parents, child.data());
  const std::size_t source_of_agent[3] = {2, 0, 1};
  for (std::size_t i = 0; i < layout.num_agents(); ++i) {
    for (std::size_t k = 0; k < layout.agent_size(i); ++k) {
      const std::size_t g = layout.agent_offset(i) + k;
      EXPECT_EQ(child[g], static_cast<Gene>(100 * source_of_agent[i] + g));
    }
  }
}

TEST(TeamCrossover, SameParentForEverySlotCopiesTheTeam) {
  const TeamLayout layout({4, 4});
  std::vector<Gene> team = {1, 2, 3, 4, 5, 6, 7, 8}, child(8);
  const std::vector<const Gene*> parents = {team.data(), team.data()};
  team_crossover(layout, parents, child.data());
  EXPECT_EQ(child, team);
}

}  // namespace
}  // namespace mixme
