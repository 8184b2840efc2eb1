#pragma once
// Which initial states the training evaluation draws (config key `reset_states`):
//   per_episode (default): every episode of every iteration starts from a fresh state;
//   per_slot: the paper's code (QDax's scoring with a reset state created once): batch slot b's
//     state is drawn once and reused by every iteration of the run, so an offspring's fitness
//     is that of a fixed start, and a better score is never a luckier start.
// docs/ALGORITHM-NOTES.md says what each measures.

#include <string>
#include <vector>

namespace mixme {

enum class ResetStates { kPerEpisode, kPerSlot };
std::vector<std::string> reset_states_names();  // "per_episode", "per_slot"
const char* reset_states_name(ResetStates value);
// Throws InputError naming the key `reset_states` and the valid choices for an unknown name.
ResetStates parse_reset_states(const std::string& name);

}  // namespace mixme
