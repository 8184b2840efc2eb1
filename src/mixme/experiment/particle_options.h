#pragma once
// The config side of the particle tasks (env simple_spread): the config keys' defaults and
// checks, and the task options a config gives. Kept apart from config.cc / experiment.cc so
// that those call it in a few lines.

#include "mixme/experiment/config.h"
#include "mixme/particles/particle_task.h"

namespace mixme {

// True when cfg.env names a particle task (simple_spread).
bool is_particle_config(const ExperimentConfig& cfg);
// The particle task cfg names (cfg validated); agents 0 = 3.
ParticleTaskOptions particle_task_options(const ExperimentConfig& cfg);
// validate_config's part for the particle keys: for a particle env checks agents (2..48),
// particles.*, and the robot-only keys (partition, descriptor, reward, contact_forces,
// robot.integrator at their defaults), and sets episode_length to 25 unless it was given;
// for any other target refuses particles.* values other than their defaults. Throws
// InputError naming the key.
void validate_particle_config(ExperimentConfig* cfg);

}  // namespace mixme
