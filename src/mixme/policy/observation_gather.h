#pragma once
// The float observation of a set of agent views read from an mjData, exactly as TeamPolicy
// feeds its agents (each source clipped to [-clip, clip], then converted to float), without
// any MLP: what the transition recorder (rollout) stores for the gradient methods.

#include <mujoco/mujoco.h>

#include <cstddef>
#include <vector>

#include "mixme/robots/observation.h"

namespace mixme {

// The mjData array an ObsSource field addresses.
const double* observation_field(const mjData* d, ObsField field);

class ObservationGather {
 public:
  // views: the sources, concatenated in order (e.g. a team's agent views, or {full view}).
  explicit ObservationGather(const std::vector<AgentView>& views);
  std::size_t size() const { return clip_.size(); }
  // Points the gather at d (call again for another mjData).
  void bind(const mjData* d);
  // out[size()] <- the current observation of the bound d.
  void gather(float* out) const;

 private:
  std::vector<const double*> sources_;
  std::vector<double> clip_;
  std::vector<AgentView> owned_;
};

}  // namespace mixme
