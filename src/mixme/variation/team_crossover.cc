#include "mixme/variation/team_crossover.h"

#include <algorithm>
#include <cstddef>

namespace mixme {

void team_crossover(const TeamLayout& layout, std::span<const Gene* const> parents, Gene* child) {
  for (std::size_t i = 0; i < layout.num_agents(); ++i) {
    const Gene* src = parents[i] + layout.agent_offset(i);
    std::copy(src, src + layout.agent_size(i), child + layout.agent_offset(i));
  }
}

namespace {

void make(const OperatorCall& call) {
  for (std::size_t k = 0; k < call.count; ++k) {
    team_crossover(*call.layout, {call.parents + k * call.num_parents, call.num_parents},
                   call.children[k]);
  }
}

}  // namespace

constinit const OperatorDef kTeamCrossoverOperator = {
    .name = "crossover",
    .help = "batch share of team crossover (default: method)",
    .parents = 0,
    .min_agents = 2,
    .purpose = Purpose::kCrossover,
    .make = make,
    .always_in_metrics = true,
};

}  // namespace mixme
