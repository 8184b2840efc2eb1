#pragma once
// A team policy: one MLP per agent view (agent_views() in robots/factorisation.h; the
// single-agent baseline is one view over the full observation). Each agent reads its
// observation sources from mjData, converted to float once per step, and writes its actions
// to its actuators' entries of the global action (ctrl) vector. Its outputs are mapped onto
// those actuators' ctrlrange ([-1, 1] for an actuator without limits).
//
// Depends on the robots library for the observation types (robots/observation.h) and on
// MuJoCo's mjModel/mjData structs; it calls no MuJoCo function.

#include <mujoco/mujoco.h>

#include <cstddef>
#include <vector>

#include "hwy/aligned_allocator.h"
#include "mixme/core/team.h"
#include "mixme/core/types.h"
#include "mixme/policy/mlp.h"
#include "mixme/robots/observation.h"

namespace mixme {

// The MLP shape of an agent: input = its observation size, output = its action size.
MlpShape agent_mlp_shape(const AgentView& view, const std::vector<std::size_t>& hidden);
// Per-agent parameter counts of a team of these views.
TeamLayout team_policy_layout(const std::vector<AgentView>& views,
                              const std::vector<std::size_t>& hidden);

class TeamPolicy {
 public:
  // Throws InputError if a view has no observation or no actuator, or names an actuator or
  // an observation index outside the model.
  TeamPolicy(const mjModel* model, std::vector<AgentView> views,
             const std::vector<std::size_t>& hidden);

  std::size_t num_agents() const { return views_.size(); }
  const std::vector<AgentView>& views() const { return views_; }
  const Mlp& agent(std::size_t i) const { return mlps_[i]; }
  const TeamLayout& layout() const { return layout_; }
  int num_actuators() const { return num_actuators_; }

  // Points the observation gather at d (an mjData of the same model); call again for another d.
  void bind(const mjData* d);
  // Loads one team's genes (layout() order: agent 0's block, agent 1's block, ...).
  void set_team(const Gene* team);
  // action[num_actuators()] <- every agent's MLP on its current observation of the bound d.
  // Entries of actuators no agent drives are left untouched. Allocates nothing.
  void act(double* action);
  // The observation agent i used in the last act() (view order, float).
  const float* last_observation(std::size_t i) const { return observation_.get() + obs_offset_[i]; }

 private:
  std::vector<AgentView> views_;
  std::vector<Mlp> mlps_;
  TeamLayout layout_;
  int num_actuators_ = 0;
  std::vector<std::size_t> obs_offset_;  // per agent, start in observation_ / sources_
  std::vector<const double*> sources_;   // every agent's sources, resolved against the bound d
  std::vector<double> clip_;             // per source
  hwy::AlignedFreeUniquePtr<float[]> observation_;
  std::vector<double> agent_action_;  // widest agent's action
};

}  // namespace mixme
