#include "mixme/rollout/reset_states.h"

#include "mixme/core/enum_names.h"

namespace mixme {

namespace {

constexpr EnumName<ResetStates> kResetStatesNames[] = {
    {ResetStates::kPerEpisode, "per_episode"},
    {ResetStates::kPerSlot, "per_slot"},
};

}  // namespace

std::vector<std::string> reset_states_names() { return enum_names(kResetStatesNames); }

const char* reset_states_name(ResetStates value) { return enum_name(kResetStatesNames, value); }

ResetStates parse_reset_states(const std::string& name) {
  return parse_enum(kResetStatesNames, "reset_states", name);
}

}  // namespace mixme
