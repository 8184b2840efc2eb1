#pragma once
// What `mixme envs` shows about each robot: its agents, observation and action sizes per
// partition, feet, descriptors, dysfunction leg and QD offsets.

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
  bool sized = false;                      // many-agent: the partition sizes the body
  std::vector<std::string> feet;           // foot body names, in descriptor order
  std::vector<std::string> descriptor;     // feet_contact entry names (the robot's events)
  std::vector<std::string> descriptors;    // the descriptor kinds it provides (descriptor.h)
  std::vector<std::string> leg_actuators;  // scaled by Perturbation::leg_strength
  double qd_offset_per_step = 0.0;         // -min_reward_per_step(); x episode length = QD offset
  // The same under every other reward of the reward table (reward_kind.h), in table order.
  std::vector<double> other_reward_offsets_per_step;
};

// One summary per robot_names() entry, built from the robots themselves (default options),
// and for a many-agent robot one per sized_robot_examples() partition.
std::vector<RobotSummary> robot_summaries();
// partition sizes a many-agent robot ("" = its default); the summary is of that partition.
RobotSummary summarise_robot(const std::string& name, const std::string& partition = "");

// A fixed-width text table, one row per robot, as `mixme envs` prints it; with
// episode_length > 0 an extra column gives the episode QD offset.
std::string format_robot_table(const std::vector<RobotSummary>& summaries, int episode_length = 0);

}  // namespace mixme
