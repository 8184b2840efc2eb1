#include "mixme/robots/reward_kind.h"

#include "mixme/core/error.h"
#include "mixme/core/name_table.h"
#include "mixme/robots/robot.h"

namespace mixme {
namespace {

// Reward omni: term 0 (forward) = 0, reward = the sum of the other terms in order.
void drop_forward_term(StepResult* result, double* terms, std::size_t num_terms) {
  terms[0] = 0.0;
  double reward = terms[1];
  for (std::size_t t = 2; t < num_terms; ++t) reward += terms[t];
  result->reward = reward;
}

// Append only: an entry's address is the kind, its position the order users see.
constexpr RewardDef kRewardTable[] = {
    {"forward", "the Gymnasium v5 reward", nullptr, true},
    {"omni", "without its forward term: survival and control costs, QDax's omni tasks",
     drop_forward_term, false},
};

}  // namespace

std::vector<std::string> reward_kind_names() { return table_names(kRewardTable); }

const char* reward_kind_name(RewardKind kind) { return kind ? kind->name : "unknown"; }

std::string reward_kind_help() { return table_help(kRewardTable); }

RewardKind default_reward_kind() { return &kRewardTable[0]; }

RewardKind parse_reward_kind(const std::string& name) {
  for (const RewardDef& def : kRewardTable) {
    if (name == def.name) return &def;
  }
  fail_unknown("reward", name, reward_kind_names());
}

}  // namespace mixme
