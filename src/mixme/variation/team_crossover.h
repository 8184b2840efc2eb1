#pragma once
// Team crossover, the Mix-ME operator: offspring agent i is agent i of parent team i.

#include <span>

#include "mixme/core/team.h"
#include "mixme/core/types.h"
#include "mixme/variation/operator.h"

namespace mixme {

// parents[i] points at a whole team (layout.total() genes); parents.size() ==
// layout.num_agents(). Parents are drawn by the caller (uniformly, with replacement), so the
// operator itself is deterministic. child holds layout.total() genes.
void team_crossover(const TeamLayout& layout, std::span<const Gene* const> parents, Gene* child);

// Table entry "crossover": one parent per agent, at least 2 agents, no draws (its stream
// kCrossover is reserved); no parameters.
extern const OperatorDef kTeamCrossoverOperator;

}  // namespace mixme
