#pragma once
// The rewards a robot can pay (config key `reward`), one entry each: its Gymnasium v5 reward,
// or the "omni" reward QDax pairs with the final x-y position descriptor (the v5 reward
// without its forward speed term: survival, control and contact costs only). The config
// key's help, its error for an unknown name and `mixme envs` are built from this table. To
// add one: append an entry to kRewardTable (reward_kind.cc).

#include <cstddef>
#include <string>
#include <vector>

namespace mixme {

struct StepResult;

struct RewardDef {
  const char* name;  // the config value
  const char* help;  // one line for help texts and docs
  // Rewrites a step that did not diverge after the robot's own rules: its terms
  // (Robot::term_names() order, num_terms of them) and result->reward. nullptr: the robot's
  // reward as it is.
  void (*apply)(StepResult* result, double* terms, std::size_t num_terms);
  // True if the reward keeps term 0 (forward): a robot's offset then allows for its
  // backward speed (Robot::backward_bound), else for none.
  bool pays_forward;
};

// A reward kind is its table entry.
using RewardKind = const RewardDef*;

std::vector<std::string> reward_kind_names();  // table order: "forward", "omni", ...
const char* reward_kind_name(RewardKind kind);
// "forward (...) | omni (...)" for help texts.
std::string reward_kind_help();
// The default (first entry): forward.
RewardKind default_reward_kind();
// Throws InputError naming the key `reward` and the valid choices for an unknown name.
RewardKind parse_reward_kind(const std::string& name);

}  // namespace mixme
