#pragma once
// The joint graph a robot declares for the MaMuJoCo obsk factorisation: nodes are actuated
// joints, hyperedges join them, partitions assign nodes to agents.

#include <map>
#include <string>
#include <vector>

#include "mixme/robots/observation.h"

namespace mixme {

struct JointGraph {
  // Node labels are joint names of the model; each node's actuator is the motor on that joint.
  std::vector<std::string> nodes;
  // Each hyperedge lists node labels that are mutually adjacent.
  std::vector<std::vector<std::string>> hyperedges;
  // Partition name -> agents -> node labels, e.g. "4x2" -> {{hip_1, ankle_1}, ...}.
  std::map<std::string, std::vector<std::vector<std::string>>> partitions;
  std::string default_partition;
  // Observation categories per depth (depth 0, 1, ...; the last entry repeats for deeper
  // levels). Default [[qpos, qvel], [qpos]].
  std::vector<std::vector<ObsField>> categories;
  // Appended to every agent's observation (root height, orientation, velocities).
  std::vector<ObsSource> globals;
  int obsk = 1;
  // Bodies a node reads for the body categories (cinert, cvel, cfrc_ext), by body name. A node
  // not listed reads its joint's own body. Within one agent each body is read at most once per
  // category (first node in order wins), as in MaMuJoCo; e.g. Humanoid's abdomen_y reads
  // torso, lwaist, pelvis, which gives its 242/170 observation sizes.
  std::map<std::string, std::vector<std::string>> node_bodies;
  // Clip per field for the node categories (globals carry their own clip), e.g. Hopper
  // {kQvel: 10}; a field not listed is not clipped.
  std::map<ObsField, double> field_clip;
};

}  // namespace mixme
