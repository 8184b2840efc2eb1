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

}  // namespace mixme
