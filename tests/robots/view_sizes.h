#pragma once
// The sizes of a factorisation's agent views, agent by agent, so that a robot test states a
// partition's sizes in one line: EXPECT_THAT(obs_sizes(views), ElementsAre(12, 12)).

#include <vector>

#include "mixme/robots/observation.h"

namespace mixme::testing {

// views[a].obs_size() for each agent a.
inline std::vector<int> obs_sizes(const std::vector<AgentView>& views) {
  std::vector<int> sizes;
  for (const AgentView& v : views) sizes.push_back(v.obs_size());
  return sizes;
}

// views[a].act_size() for each agent a.
inline std::vector<int> act_sizes(const std::vector<AgentView>& views) {
  std::vector<int> sizes;
  for (const AgentView& v : views) sizes.push_back(v.act_size());
  return sizes;
}

}  // namespace mixme::testing
