#pragma once
// What `mixme envs` shows about the particle tasks: for a few team sizes, the observation and
// action sizes per agent, the single-agent MLP's sizes, the descriptors and the QD offset.

#include <string>

namespace mixme {

// A fixed-width text table; episode_length 0 = the task's default (25).
std::string format_particle_table(int episode_length = 0);

}  // namespace mixme
