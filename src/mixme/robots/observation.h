#pragma once
// An observation is a gather over mjData fields. The single-agent view (Gymnasium v5 layout)
// and every factorised agent's view are lists of sources, so one routine builds them all.

#include <mujoco/mujoco.h>

#include <limits>
#include <string>
#include <vector>

namespace mixme {

enum class ObsField { kQpos, kQvel, kCinert, kCvel, kQfrcActuator, kCfrcExt };

// One value: field[index], clipped to [-clip, clip] (infinite = no clip).
struct ObsSource {
  ObsField field;
  int index;
  double clip = std::numeric_limits<double>::infinity();
};

// What one agent sees and drives.
struct AgentView {
  std::string name;
  std::vector<ObsSource> observation;
  std::vector<int> actuators;  // global actuator (ctrl) index of each action entry
  // True if any source reads cfrc_ext (needs mj_rnePostConstraint after the step).
  bool needs_contact_forces() const;
  int obs_size() const { return static_cast<int>(observation.size()); }
  int act_size() const { return static_cast<int>(actuators.size()); }
};

// Writes view.obs_size() values into out.
void gather_observation(const mjData* d, const AgentView& view, double* out);

}  // namespace mixme
