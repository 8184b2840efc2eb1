#include "mixme/robots/summary.h"

#include <fmt/format.h>

#include <algorithm>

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
  std::vector<std::vector<std::string>> rows = {{"robot", "partition", "agents", "obs/agent",
                                                 "act/agent", "full obs", "actuators", "feet",
                                                 "leg (dysfunction)", "offset/step"}};
  if (episode_length > 0) rows[0].push_back(fmt::format("offset/{}", episode_length));
  for (const RobotSummary& s : summaries) {
    rows.push_back({s.name, s.default_partition, std::to_string(s.agent_obs_sizes.size()),
                    join(s.agent_obs_sizes, ","), join(s.agent_act_sizes, ","),
                    std::to_string(s.full_obs_size), std::to_string(s.num_actuators),
                    join(s.feet, ","), join(s.leg_actuators, ","),
                    fmt::format("{:.4g}", s.qd_offset_per_step)});
    if (episode_length > 0)
      rows.back().push_back(fmt::format("{:.6g}", s.qd_offset_per_step * episode_length));
  }
  std::vector<size_t> width(rows[0].size(), 0);
  for (const auto& row : rows) {
    for (size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::string out;
  for (const auto& row : rows) {
    std::string line;
    for (size_t c = 0; c < row.size(); ++c) line += fmt::format("{:<{}}  ", row[c], width[c]);
    out += line.substr(0, line.find_last_not_of(' ') + 1) + "\n";
  }
  out +=
      "obs/act per agent: default partition (MaMuJoCo obsk=1); full obs: single-agent view; "
      "descriptor = fraction of steps each foot touches the floor; offset = QD score offset "
      "(-min reward per step)\n";
  for (const RobotSummary& s : summaries) {
    out += fmt::format("{} partitions: {}\n", s.name, join(s.partitions, ", "));
  }
  return out;
}

}  // namespace mixme
