#pragma once
// A robot: an MJCF model plus its step rules (reward terms, termination), its Gymnasium v5
// observation, its joint graph for factorisation, its feet and its dysfunction leg.
// A Robot is immutable after construction and shared by all threads; each thread owns its
// mjData (make_data()).

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "mixme/core/rng.h"
#include "mixme/robots/integrator.h"
#include "mixme/robots/joint_graph.h"
#include "mixme/robots/observation.h"
#include "mixme/robots/perturbation.h"
#include "mixme/robots/reward_kind.h"

namespace mixme {

struct RobotOptions {
  bool contact_forces = false;  // Ant: append clip(cfrc_ext[1:], +-1) to the observation
  Perturbation perturbation;
  // The partition the robot will be factorised with. A many-agent robot builds the body it
  // names ("AxS": A agents of S segments, A*S segments); "" = its default. Others ignore it.
  std::string partition;
  Integrator integrator = kModelIntegrator;  // config key robot.integrator (integrator.h)
  // The reward (config key `reward`, reward_kind.h): forward = the robot's Gymnasium v5
  // reward; omni = the same without its forward term (term 0 reads 0), as QDax's
  // NoForwardRewardWrapper.
  RewardKind reward = default_reward_kind();
};

struct StepResult {
  double reward = 0.0;      // sum of the terms written by step()
  bool terminated = false;  // unhealthy or non-finite state
  bool diverged = false;    // the state became non-finite (or MuJoCo reset it); implies terminated
  // Bit i set if the robot's event i (Robot::event_names()) happened in this control step:
  // for robots with feet, bit f = foot f touched the floor at any substep. The feet_contact
  // descriptor (descriptor.h) averages these over an episode.
  unsigned event_mask = 0;
};

using ModelPtr = std::unique_ptr<mjModel, void (*)(mjModel*)>;
using DataPtr = std::unique_ptr<mjData, void (*)(mjData*)>;

class Robot {
 public:
  virtual ~Robot() = default;

  const std::string& name() const { return name_; }
  const mjModel* model() const { return model_.get(); }
  DataPtr make_data() const;
  int frame_skip() const { return frame_skip_; }
  double dt() const { return model_->opt.timestep * frame_skip_; }
  int num_actuators() const { return model_->nu; }

  // Reward term names, e.g. {"forward", "healthy", "control", "contact"}; term 0 is always
  // "forward" (the speed term reward omni drops).
  const std::vector<std::string>& term_names() const { return term_names_; }
  // The single-agent view: Gymnasium v5 observation, all actuators in ctrl order.
  const AgentView& full_view() const { return full_view_; }
  const JointGraph& joint_graph() const { return graph_; }
  // Body ids of the feet, in event order (empty for a footless robot).
  const std::vector<int>& foot_bodies() const { return foot_bodies_; }
  // The per-step events of StepResult::event_mask: one per foot (named after the foot body);
  // a footless robot names its own events. The feet_contact descriptor has one entry each.
  const std::vector<std::string>& event_names() const { return event_names_; }
  // The main body (the torso, body 1 on every robot): final_xy reads its x-y position.
  int main_body() const { return main_body_; }
  // Actuator ids of the leg scaled by Perturbation::leg_strength.
  const std::vector<int>& leg_actuators() const { return leg_actuators_; }
  // Lower bound of the reward per control step (so qd offset = episode_length x this), for
  // the reward options().reward selects.
  double min_reward_per_step() const { return min_reward_per_step_; }
  // The options the robot was built with (perturbation already applied to model()).
  const RobotOptions& options() const { return options_; }
  // Resets d to a random initial state (Gymnasium-style noise, reset_state()). Afterwards
  // every mjData field the robot's views read is valid: cfrc_ext too (mj_rnePostConstraint)
  // when the observation reads it, so callers never apply that rule themselves.
  void reset(mjData* d, Rng& rng) const;
  // ctrl = action (num_actuators values), frame_skip substeps, then the reward terms
  // (term_names() order) into terms (step_rules()); the reward entry then rewrites a step
  // that did not diverge (omni zeroes term 0 and sums the rest). A non-finite state
  // terminates. Like reset(), leaves cfrc_ext valid when the reward or the observation reads
  // it.
  StepResult step(mjData* d, const double* action, double* terms) const {
    StepResult result = step_rules(d, action, terms);
    if (options_.reward->apply && !result.diverged) {
      options_.reward->apply(&result, terms, term_names_.size());
    }
    return result;
  }

 protected:
  // The subclass's reset: noise on the initial state, then mj_forward.
  virtual void reset_state(mjData* d, Rng& rng) const = 0;
  // The subclass's step: simulate(), then its Gymnasium v5 reward terms and termination.
  virtual StepResult step_rules(mjData* d, const double* action, double* terms) const = 0;

  Robot() : model_(nullptr, mj_deleteModel) {}
  // Loads models/<file> (see model_path.h), applies options.perturbation. Throws InputError
  // with MuJoCo's message if the model does not compile.
  void load_model(const std::string& file, const RobotOptions& options);
  // The same from MJCF text (a generated model); `label` names it in errors.
  void load_model_xml(const std::string& xml, const std::string& label,
                      const RobotOptions& options);
  // Resolves foot body names and leg actuator names to ids; throws if one is missing. Call
  // after load_model; set_feet also names the events after the feet; set_leg scales the
  // leg's gears, so it is called once.
  void set_feet(const std::vector<std::string>& bodies);
  void set_leg(const std::vector<std::string>& actuators);
  // Runs frame_skip substeps of mj_step with ctrl = action, ORing the feet contacts seen after
  // each substep into event_mask. Divergence (diverged = terminated = true, reward 0): a
  // non-finite action entry (nothing is stepped), a non-finite qpos/qvel/qacc after a substep,
  // or MuJoCo's automatic reset on a bad qpos/qvel/qacc (its warning counters; simulate zeroes
  // them before each substep). Stops at the first diverged substep. Then, if not diverged and
  // the reward or the observation reads cfrc_ext, one mj_rnePostConstraint. Allocates nothing.
  // step() starts from this result: if diverged it writes zero terms and returns it as is,
  // else it adds its reward terms and its healthy termination.
  StepResult simulate(mjData* d, const double* action) const;
  // The backward speed bound (m/s) a subclass's min_reward_per_step allows for: `bound` under
  // a reward that pays the forward term (forward), 0 otherwise (omni). Call after load_model.
  double backward_bound(double bound) const { return options_.reward->pays_forward ? bound : 0.0; }

  std::string name_;
  ModelPtr model_;
  int frame_skip_ = 1;
  std::vector<std::string> term_names_;
  AgentView full_view_;
  JointGraph graph_;
  std::vector<int> foot_bodies_;
  std::vector<std::string> event_names_;
  int main_body_ = 1;
  std::vector<int> leg_actuators_;
  double min_reward_per_step_ = 0.0;
  RobotOptions options_;
  // Set by a subclass whose reward reads cfrc_ext (the observation is checked by Robot).
  bool reward_reads_contact_forces_ = false;

 private:
  // True if the observation (the full view or a node category) reads cfrc_ext.
  bool observes_contact_forces() const;
};

// Number of MuJoCo warnings raised in this process (all threads). Robot routes MuJoCo's
// warning callback so only the first few are printed to stderr; the rest are only counted.
std::uint64_t mujoco_warning_count();

// A MuJoCo error (mju_error: a failed allocation, a bad model): MuJoCo's own handler would
// write MUJOCO_LOG.TXT into the working folder and wait for Enter on a terminal; the handler
// installed with the first robot (or by install_mujoco_handlers) throws this instead.
struct MujocoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Installs the warning and error handlers (idempotent; done by every model load).
void install_mujoco_handlers();

}  // namespace mixme
