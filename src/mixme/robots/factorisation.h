#pragma once
// The MaMuJoCo obsk rule: from a robot's joint graph and a partition, each agent's
// observation sources (own nodes at depth 0, neighbours at depth 1, ..., then globals) and
// its actuators.

#include <string>
#include <vector>

#include "mixme/robots/robot.h"

namespace mixme {

// One view per agent of the partition, in the partition's agent order. Observation: depth 0
// (the agent's nodes), then depth 1..obsk (nodes sharing a hyperedge with the previous depth,
// not seen before), each depth sorted by label; for each node the depth's categories (qpos ->
// the joint's qpos address, qvel and qfrc_actuator -> its dof address, cinert/cvel/cfrc_ext ->
// 10/6/6 values of each of the node's bodies not yet read by this agent); then the graph's
// globals. Actions: the actuator on each own node's joint, in partition order.
// Throws InputError listing the robot's partitions if `partition` is unknown, or if an
// actuator does not belong to exactly one agent.
std::vector<AgentView> factorise(const Robot& robot, const std::string& partition);

// The agent views of a method: the full view alone for single-agent, else factorise()
// (an empty partition means the graph's default_partition).
std::vector<AgentView> agent_views(const Robot& robot, bool single_agent,
                                   const std::string& partition);

}  // namespace mixme
