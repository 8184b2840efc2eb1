#pragma once
// The MaMuJoCo obsk rule: from a robot's joint graph and a partition, each agent's
// observation sources (own nodes at depth 0, neighbours at depth 1, ..., then globals) and
// its actuators.

#include <string>
#include <vector>

#include "mixme/robots/robot.h"

namespace mixme {

// Throws InputError listing the robot's partitions if `partition` is unknown.
std::vector<AgentView> factorise(const Robot& robot, const std::string& partition);

// The agent views of a method: the full view alone for single-agent, else factorise().
std::vector<AgentView> agent_views(const Robot& robot, bool single_agent,
                                   const std::string& partition);

}  // namespace mixme
