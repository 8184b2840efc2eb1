#include "mixme/robots/summary.h"

#include <fmt/format.h>

#include "mixme/robots/factorisation.h"
#include "mixme/robots/registry.h"

namespace mixme {
namespace {

template <typename T>
std::string join(const std::vector<T>& items, const char* separator) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i) out += separator;
    out += fmt::format("{}", items[i]);
  }
  return out;
}

}  // namespace

RobotSummary summarise_robot(const std::string& name) {
  const auto robot = make_robot(name);
  const mjModel* m = robot->model();
  RobotSummary s;
  s.name = robot->name();
  for (const auto& [partition, agents] : robot->joint_graph().partitions)
    s.partitions.push_back(partition);
  s.default_partition = robot->joint_graph().default_partition;
  for (const AgentView& view : factorise(*robot, s.default_partition)) {
    s.agent_obs_sizes.push_back(view.obs_size());
    s.agent_act_sizes.push_back(view.act_size());
  }
  s.full_obs_size = robot->full_view().obs_size();
  s.num_actuators = robot->num_actuators();
  for (int body : robot->foot_bodies()) s.feet.emplace_back(mj_id2name(m, mjOBJ_BODY, body));
  s.descriptor_dim = static_cast<int>(robot->foot_bodies().size());
  for (int a : robot->leg_actuators())
    s.leg_actuators.emplace_back(mj_id2name(m, mjOBJ_ACTUATOR, a));
  s.qd_offset_per_step = -robot->min_reward_per_step();
  return s;
}

std::vector<RobotSummary> robot_summaries() {
  std::vector<RobotSummary> summaries;
  for (const std::string& name : robot_names()) summaries.push_back(summarise_robot(name));
  return summaries;
}

std::string format_robot_table(const std::vector<RobotSummary>& summaries, int episode_length) {
  const bool with_episode = episode_length > 0;
  std::string out = fmt::format("{:<12} {:<10} {:>7} {:<22} {:<14} {:>4} {:<32} {:<28} {:>9}",
                                "robot", "partition", "agents", "obs per agent", "act per agent",
                                "full", "feet (descriptor)", "leg (dysfunction)", "offset/st");
  if (with_episode) out += fmt::format(" {:>10}", fmt::format("offset/{}", episode_length));
  out += "\n";
  for (const RobotSummary& s : summaries) {
    out += fmt::format("{:<12} {:<10} {:>7} {:<22} {:<14} {:>4} {:<32} {:<28} {:>9.4g}", s.name,
                       s.default_partition, s.agent_obs_sizes.size(), join(s.agent_obs_sizes, ","),
                       join(s.agent_act_sizes, ","),
                       fmt::format("{}/{}", s.full_obs_size, s.num_actuators),
                       fmt::format("{} ({})", join(s.feet, ","), s.descriptor_dim),
                       join(s.leg_actuators, ","), s.qd_offset_per_step);
    if (with_episode) out += fmt::format(" {:>10.6g}", s.qd_offset_per_step * episode_length);
    out += "\n";
  }
  out +=
      "full = single-agent observation size / actuators; offset/st = QD offset per step "
      "(-min reward per step)\n";
  for (const RobotSummary& s : summaries) {
    out += fmt::format("{}: partitions {}\n", s.name, join(s.partitions, ", "));
  }
  return out;
}

}  // namespace mixme
