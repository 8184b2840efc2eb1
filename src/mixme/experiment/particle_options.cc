#include "mixme/experiment/particle_options.h"

#include "mixme/core/error.h"
#include "mixme/emitter/method.h"
#include "mixme/robots/descriptor.h"
#include "mixme/robots/reward_kind.h"

namespace mixme {

namespace {

constexpr std::size_t kDefaultSpreadAgents = 3;

}  // namespace

bool is_particle_config(const ExperimentConfig& cfg) { return is_particle_task(cfg.env); }

ParticleTaskOptions particle_task_options(const ExperimentConfig& cfg) {
  ParticleTaskOptions o;
  o.task = cfg.env;
  o.agents = cfg.agents > 0 ? static_cast<std::size_t>(cfg.agents) : kDefaultSpreadAgents;
  o.actions = parse_spread_actions(cfg.particles_actions);
  o.local_ratio = cfg.particles_local_ratio;
  o.single_agent = single_agent(parse_method(cfg.method));
  o.episode_length = static_cast<int>(cfg.episode_length);
  o.hidden.assign(cfg.policy_hidden.begin(), cfg.policy_hidden.end());
  o.threads = static_cast<int>(cfg.threads);
  o.episodes = static_cast<int>(cfg.episodes);
  o.descriptor = parse_spread_descriptor(cfg.particles_descriptor);
  o.reset_states = parse_reset_states(cfg.reset_states);
  return o;
}

void validate_particle_config(ExperimentConfig* cfg) {
  ExperimentConfig& c = *cfg;
  const ExperimentConfig defaults;
  if (!is_particle_config(c)) {
    if (c.particles_actions != defaults.particles_actions ||
        c.particles_local_ratio != defaults.particles_local_ratio ||
        c.particles_descriptor != defaults.particles_descriptor) {
      throw InputError(
          "particles.actions, particles.local_ratio and particles.descriptor apply "
          "to env " +
          join_choices(particle_task_names()) + " only; " + c.target() +
          " has its own actions, reward and descriptor");
    }
    return;
  }
  parse_spread_actions(c.particles_actions);        // InputError naming the valid choices
  parse_spread_descriptor(c.particles_descriptor);  // likewise
  if (!(c.particles_local_ratio >= 0.0 && c.particles_local_ratio <= 1.0)) {
    throw InputError(
        "config key 'particles.local_ratio' must be in [0, 1] (the weight of the "
        "collision reward; the distance reward gets 1 - local_ratio)");
  }
  if (c.agents != 0 && (c.agents < kMinSpreadAgents || c.agents > kMaxSpreadAgents)) {
    throw InputError("config key 'agents' = " + std::to_string(c.agents) + ": " + c.env +
                     " takes " + std::to_string(kMinSpreadAgents) + " to " +
                     std::to_string(kMaxSpreadAgents) + " agents (0 = 3)");
  }
  if (!c.partition.empty()) {
    throw InputError("config key 'partition' applies to robots; " + c.env +
                     " has one agent per particle (set agents: N)");
  }
  if (c.descriptor != defaults.descriptor || c.reward != defaults.reward || c.contact_forces ||
      c.robot_integrator != defaults.robot_integrator) {
    throw InputError("descriptor, reward, contact_forces and robot.integrator apply to robots; " +
                     c.env + " chooses its descriptor with particles.descriptor (" +
                     join_choices(spread_descriptor_names()) + ")");
  }
  if (!c.episode_length_set && c.episode_length == defaults.episode_length) {
    c.episode_length = SpreadConstants::kDefaultEpisodeLength;
  }
}

}  // namespace mixme
