#include "mixme/robots/summary.h"

#include <fmt/format.h>

#include <algorithm>

#include "mixme/core/error.h"
#include "mixme/robots/descriptor.h"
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

// The feet by name (a sized robot's many feet as "<count> feet <first>..<last>"); a footless
// robot's per-agent events as "<count> x <event>" (from the names "agent_<k>_<event>").
std::string descriptor_text(const RobotSummary& s) {
  if (s.descriptor.empty()) return "";
  if (s.sized && s.feet.size() > 4) {
    return fmt::format("{} feet {}..{}", s.feet.size(), s.feet.front(), s.feet.back());
  }
  if (!s.feet.empty()) return join(s.feet, ",");
  const std::string& first = s.descriptor.front();
  const std::size_t second_underscore = first.find('_', first.find('_') + 1);
  return fmt::format("{} x {}", s.descriptor.size(), first.substr(second_underscore + 1));
}

}  // namespace

RobotSummary summarise_robot(const std::string& name, const std::string& partition) {
  RobotOptions options;
  options.partition = partition;
  const auto robot = make_robot(name, options);
  const mjModel* m = robot->model();
  RobotSummary s;
  s.name = robot->name();
  for (const auto& [partition, agents] : robot->joint_graph().partitions)
    s.partitions.push_back(partition);
  s.default_partition = robot->joint_graph().default_partition;
  s.sized = !sized_robot_examples(name).empty();
  for (const AgentView& view : factorise(*robot, s.default_partition)) {
    s.agent_obs_sizes.push_back(view.obs_size());
    s.agent_act_sizes.push_back(view.act_size());
  }
  s.full_obs_size = robot->full_view().obs_size();
  s.num_actuators = robot->num_actuators();
  for (int body : robot->foot_bodies()) s.feet.emplace_back(mj_id2name(m, mjOBJ_BODY, body));
  s.descriptor = robot->event_names();
  for (DescriptorKind kind : descriptor_table()) {
    Descriptor unused;
    if (try_make_descriptor(*robot, kind, &unused)) s.descriptors.push_back(kind->name);
  }
  for (int a : robot->leg_actuators())
    s.leg_actuators.emplace_back(mj_id2name(m, mjOBJ_ACTUATOR, a));
  s.qd_offset_per_step = -robot->min_reward_per_step();
  for (const std::string& reward : reward_kind_names()) {
    if (parse_reward_kind(reward) == default_reward_kind()) continue;
    options.reward = parse_reward_kind(reward);
    s.other_reward_offsets_per_step.push_back(-make_robot(name, options)->min_reward_per_step());
  }
  return s;
}

std::vector<RobotSummary> robot_summaries() {
  std::vector<RobotSummary> summaries;
  for (const std::string& name : robot_names()) {
    const std::vector<std::string> sizes = sized_robot_examples(name);
    if (sizes.empty()) summaries.push_back(summarise_robot(name));
    for (const std::string& partition : sizes)
      summaries.push_back(summarise_robot(name, partition));
  }
  return summaries;
}

std::string format_robot_table(const std::vector<RobotSummary>& summaries, int episode_length) {
  std::vector<std::vector<std::string>> rows = {
      {"robot", "partition", "agents", "obs/agent", "act/agent", "full obs", "actuators",
       "feet_contact", "descriptors", "leg (dysfunction)", "offset/step"}};
  for (const std::string& reward : reward_kind_names()) {
    if (parse_reward_kind(reward) != default_reward_kind())
      rows[0].push_back(reward + " offset/step");
  }
  if (episode_length > 0) rows[0].push_back(fmt::format("offset/{}", episode_length));
  for (const RobotSummary& s : summaries) {
    rows.push_back({s.name, s.default_partition, std::to_string(s.agent_obs_sizes.size()),
                    join(s.agent_obs_sizes, ","), join(s.agent_act_sizes, ","),
                    std::to_string(s.full_obs_size), std::to_string(s.num_actuators),
                    descriptor_text(s), join(s.descriptors, ","), join(s.leg_actuators, ","),
                    fmt::format("{:.4g}", s.qd_offset_per_step)});
    for (double offset : s.other_reward_offsets_per_step) {
      rows.back().push_back(fmt::format("{:.4g}", offset));
    }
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
  std::string descriptors;
  for (DescriptorKind kind : descriptor_table()) {
    descriptors +=
        fmt::format("{}{} = {}", descriptors.empty() ? "" : ", ", kind->name, kind->help);
  }
  out += fmt::format(
      "obs/act per agent: default partition (MaMuJoCo obsk=1); full obs: single-agent view; "
      "descriptors (config key descriptor): {}; offset = QD score offset (-min reward per step "
      "under reward {}; '<reward> offset/step': under that reward, config key reward)\n",
      descriptors, reward_kind_name(default_reward_kind()));
  std::vector<std::string> listed;
  for (const RobotSummary& s : summaries) {
    if (std::find(listed.begin(), listed.end(), s.name) != listed.end()) continue;
    listed.push_back(s.name);
    if (s.sized) {
      out += fmt::format(
          "{} partitions: any AxS = A agents of S segments (the body has A*S segments), "
          "default {}\n",
          s.name, s.default_partition);
    } else {
      out += fmt::format("{} partitions: {}\n", s.name, join(s.partitions, ", "));
    }
  }
  return out;
}

}  // namespace mixme
