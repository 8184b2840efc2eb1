#include "mixme/robots/reward_kind.h"

#include "mixme/core/error.h"

namespace mixme {

std::vector<std::string> reward_kind_names() { return {"forward", "omni"}; }

const char* reward_kind_name(RewardKind kind) {
  switch (kind) {
    case RewardKind::kForward:
      return "forward";
    case RewardKind::kOmni:
      return "omni";
  }
  return "unknown";
}

RewardKind parse_reward_kind(const std::string& name) {
  for (RewardKind kind : {RewardKind::kForward, RewardKind::kOmni}) {
    if (name == reward_kind_name(kind)) return kind;
  }
  fail_unknown("reward", name, reward_kind_names());
}

}  // namespace mixme
