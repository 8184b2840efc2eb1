#pragma once
// Which reward a robot pays (config key `reward`): its Gymnasium v5 reward, or the "omni"
// reward QDax pairs with the final x-y position descriptor (the v5 reward without its forward
// speed term: survival, control and contact costs only).

#include <string>
#include <vector>

namespace mixme {

enum class RewardKind { kForward, kOmni };
std::vector<std::string> reward_kind_names();  // "forward", "omni"
const char* reward_kind_name(RewardKind kind);
// Throws InputError naming the key `reward` and the valid choices for an unknown name.
RewardKind parse_reward_kind(const std::string& name);

}  // namespace mixme
