#include "mixme/rollout/reset_states.h"

#include "mixme/core/error.h"

namespace mixme {

std::vector<std::string> reset_states_names() { return {"per_episode", "per_slot"}; }

const char* reset_states_name(ResetStates value) {
  return value == ResetStates::kPerSlot ? "per_slot" : "per_episode";
}

ResetStates parse_reset_states(const std::string& name) {
  if (name == "per_episode") return ResetStates::kPerEpisode;
  if (name == "per_slot") return ResetStates::kPerSlot;
  throw InputError("reset_states: unknown value '" + name + "' (valid: per_episode, per_slot)");
}

}  // namespace mixme
