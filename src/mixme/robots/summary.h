#pragma once
// What `mixme envs` shows about each robot: its agents, observation and action sizes per
// partition, feet, dysfunction leg and QD offset.

#include <string>
#include <vector>

namespace mixme {

struct RobotSummary {
  std::string name;
  std::vector<std::string> partitions;
  std::string default_partition;
  std::vector<int> agent_obs_sizes;  // per agent of the default partition
  std::vector<int> agent_act_sizes;  // per agent of the default partition
  int full_obs_size = 0;             // single-agent (Gymnasium v5) observation
  int num_actuators = 0;
  std::vector<std::string> feet;           // foot body names, in descriptor order
  int descriptor_dim = 0;                  // = number of feet
  std::vector<std::string> leg_actuators;  // scaled by Perturbation::leg_strength
  double qd_offset_per_step = 0.0;         // -min_reward_per_step(); x episode length = QD offset
};

// One summary per robot_names() entry, built from the robots themselves (default options).
std::vector<RobotSummary> robot_summaries();
RobotSummary summarise_robot(const std::string& name);

// A fixed-width text table, one row per robot, as `mixme envs` prints it; with
// episode_length > 0 an extra column gives the episode QD offset.
std::string format_robot_table(const std::vector<RobotSummary>& summaries, int episode_length = 0);

}  // namespace mixme
