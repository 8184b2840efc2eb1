// A test-only operator, added by docs/EXTENDING.md's "Add an operator" steps alone
// (compiled only into mixme_extending_tests): uniform team crossover, each agent of the
// child taken whole from one of two parents by a fair coin per agent.

#include <algorithm>

#include "mixme/variation/operator_table.h"

namespace mixme {
namespace {

// Child k's agent i from parent parents[k * 2 + coin], coin = rngs[k].below(2), agents in
// order: draws only from the child's own stream.
void make(const OperatorCall& call) {
  const TeamLayout& layout = *call.layout;
  for (std::size_t k = 0; k < call.count; ++k) {
    for (std::size_t i = 0; i < layout.num_agents(); ++i) {
      const Gene* parent = call.parents[k * call.num_parents + call.rngs[k].below(2)];
      const Gene* src = parent + layout.agent_offset(i);
      std::copy(src, src + layout.agent_size(i), call.children[k] + layout.agent_offset(i));
    }
  }
}

}  // namespace

extern const OperatorDef kUniformCrossoverOperator;
constinit const OperatorDef kUniformCrossoverOperator = {
    .name = "uniform",
    .help = "batch share of uniform team crossover (default: 0)",
    .parents = 2,
    .min_agents = 2,
    .purpose = static_cast<Purpose>(static_cast<std::uint64_t>(Purpose::kFirstExternal) + 1),
    .make = make};

// Registered (in the library: one line in operator_table.h).
const OperatorRegistration kRegistration(kUniformCrossoverOperator);

}  // namespace mixme
