#include "mixme/robots/factorisation.h"

#include <algorithm>
#include <limits>
#include <map>
#include <set>

#include "mixme/core/error.h"

namespace mixme {
namespace {

// Values each body category contributes per body (mjData row width).
int body_field_width(ObsField field) {
  switch (field) {
    case ObsField::kCinert:
      return 10;
    case ObsField::kCvel:
    case ObsField::kCfrcExt:
      return 6;
    default:
      return 0;
  }
}

bool is_body_field(ObsField field) { return body_field_width(field) > 0; }

// What the factorisation needs to know of one graph node in the compiled model.
struct NodeInfo {
  int qpos_address;
  int dof_address;
  int actuator;
  std::vector<int> bodies;
};

std::vector<std::string> names_of(const mjModel* m, mjtObj type, int count) {
  std::vector<std::string> names;
  for (int i = 0; i < count; ++i) {
    const char* name = mj_id2name(m, type, i);
    if (name && *name) names.emplace_back(name);
  }
  return names;
}

NodeInfo resolve_node(const Robot& robot, const std::string& label) {
  const mjModel* m = robot.model();
  const JointGraph& graph = robot.joint_graph();
  const int joint = mj_name2id(m, mjOBJ_JOINT, label.c_str());
  if (joint < 0)
    fail_unknown(robot.name() + " graph node (joint)", label, names_of(m, mjOBJ_JOINT, m->njnt));
  NodeInfo info{m->jnt_qposadr[joint], m->jnt_dofadr[joint], -1, {}};
  for (int a = 0; a < m->nu; ++a) {
    if (m->actuator_trntype[a] != mjTRN_JOINT || m->actuator_trnid[2 * a] != joint) continue;
    if (info.actuator >= 0) {
      throw InputError(robot.name() + " graph node '" + label +
                       "' has more than one actuator on its joint");
    }
    info.actuator = a;
  }
  if (info.actuator < 0) {
    throw InputError(robot.name() + " graph node '" + label + "' has no actuator on its joint");
  }
  if (auto it = graph.node_bodies.find(label); it != graph.node_bodies.end()) {
    for (const std::string& body_name : it->second) {
      const int body = mj_name2id(m, mjOBJ_BODY, body_name.c_str());
      if (body < 0) {
        fail_unknown(robot.name() + " body of graph node '" + label + "'", body_name,
                     names_of(m, mjOBJ_BODY, m->nbody));
      }
      info.bodies.push_back(body);
    }
  } else {
    info.bodies.push_back(m->jnt_bodyid[joint]);
  }
  return info;
}

const std::vector<ObsField>& categories_at(const JointGraph& graph, int depth) {
  static const std::vector<std::vector<ObsField>> kDefault = {{ObsField::kQpos, ObsField::kQvel},
                                                              {ObsField::kQpos}};
  const auto& categories = graph.categories.empty() ? kDefault : graph.categories;
  return categories[std::min<size_t>(depth, categories.size() - 1)];
}

// Depth 0 = the agent's own nodes; depth d = nodes sharing a hyperedge with a depth d-1 node
// and not seen at a smaller depth. Each depth sorted by label (MaMuJoCo's order).
std::vector<std::vector<std::string>> nodes_by_depth(const JointGraph& graph,
                                                     const std::vector<std::string>& own) {
  std::set<std::string> seen(own.begin(), own.end());
  std::vector<std::vector<std::string>> depths = {{seen.begin(), seen.end()}};
  for (int d = 1; d <= graph.obsk; ++d) {
    std::set<std::string> next;
    for (const std::string& node : depths.back()) {
      for (const auto& edge : graph.hyperedges) {
        if (std::find(edge.begin(), edge.end(), node) == edge.end()) continue;
        for (const std::string& other : edge) {
          if (!seen.count(other)) next.insert(other);
        }
      }
    }
    seen.insert(next.begin(), next.end());
    depths.emplace_back(next.begin(), next.end());  // std::set iterates in label order
  }
  return depths;
}

AgentView build_view(const Robot& robot, const std::map<std::string, NodeInfo>& nodes,
                     const std::vector<std::string>& own, int agent) {
  const JointGraph& graph = robot.joint_graph();
  AgentView view;
  view.name = "agent_" + std::to_string(agent);
  std::map<ObsField, std::set<int>> bodies_read;
  const auto depths = nodes_by_depth(graph, own);
  for (size_t depth = 0; depth < depths.size(); ++depth) {
    for (const std::string& label : depths[depth]) {
      const NodeInfo& node = nodes.at(label);
      for (ObsField field : categories_at(graph, static_cast<int>(depth))) {
        double clip = std::numeric_limits<double>::infinity();
        if (auto it = graph.field_clip.find(field); it != graph.field_clip.end()) clip = it->second;
        if (field == ObsField::kQpos) {
          view.observation.push_back({field, node.qpos_address, clip});
        } else if (field == ObsField::kQvel || field == ObsField::kQfrcActuator) {
          view.observation.push_back({field, node.dof_address, clip});
        } else if (is_body_field(field)) {
          const int width = body_field_width(field);
          for (int body : node.bodies) {
            if (!bodies_read[field].insert(body).second) continue;
            for (int k = 0; k < width; ++k)
              view.observation.push_back({field, width * body + k, clip});
          }
        }
      }
    }
  }
  view.observation.insert(view.observation.end(), graph.globals.begin(), graph.globals.end());
  for (const std::string& label : own) view.actuators.push_back(nodes.at(label).actuator);
  return view;
}

}  // namespace

std::vector<AgentView> factorise(const Robot& robot, const std::string& partition) {
  const JointGraph& graph = robot.joint_graph();
  const auto it = graph.partitions.find(partition);
  if (it == graph.partitions.end()) {
    std::vector<std::string> valid;
    for (const auto& [name, agents] : graph.partitions) valid.push_back(name);
    fail_unknown(robot.name() + " partition", partition, valid);
  }
  std::map<std::string, NodeInfo> nodes;
  for (const std::string& label : graph.nodes) nodes.emplace(label, resolve_node(robot, label));
  for (const auto& edge : graph.hyperedges) {
    for (const std::string& label : edge) {
      if (!nodes.count(label)) fail_unknown(robot.name() + " hyperedge node", label, graph.nodes);
    }
  }

  std::vector<AgentView> views;
  std::vector<int> owners(robot.num_actuators(), 0);
  for (const auto& own : it->second) {
    for (const std::string& label : own) {
      if (!nodes.count(label)) fail_unknown(robot.name() + " partition node", label, graph.nodes);
    }
    views.push_back(build_view(robot, nodes, own, static_cast<int>(views.size())));
    for (int a : views.back().actuators) ++owners[a];
  }
  for (int a = 0; a < robot.num_actuators(); ++a) {
    if (owners[a] != 1) {
      const char* name = mj_id2name(robot.model(), mjOBJ_ACTUATOR, a);
      throw InputError(robot.name() + " partition '" + partition + "': actuator '" +
                       (name ? name : std::to_string(a)) + "' belongs to " +
                       std::to_string(owners[a]) + " agents (must be exactly one)");
    }
  }
  return views;
}

std::vector<AgentView> agent_views(const Robot& robot, bool single_agent,
                                   const std::string& partition) {
  if (single_agent) return {robot.full_view()};
  return factorise(robot, partition.empty() ? robot.joint_graph().default_partition : partition);
}

}  // namespace mixme
