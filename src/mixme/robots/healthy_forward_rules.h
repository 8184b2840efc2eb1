#pragma once
// The step rules Hopper-v5 and Walker2d-v5 share: reward = forward + healthy - control, with
// forward = forward_weight x the x velocity of the root slide (qpos[0]) over the control step,
// healthy = healthy_reward while the state after the step is healthy (else 0) and
// control = control_weight x sum a^2; the episode terminates when the state is unhealthy.
// Reset: qpos0 + U(+-reset_noise) and qvel = U(+-reset_noise).

#include <mujoco/mujoco.h>

#include <string>

#include "mixme/core/rng.h"
#include "mixme/robots/robot.h"

namespace mixme {

// A robot stepped by these rules. The constructor does what both robots share; the subclass
// sets the joint graph, feet and leg, and says what healthy means.
class HealthyForwardRobot : public Robot {
 protected:
  // Gymnasium v5's constants, the same for Hopper-v5 and Walker2d-v5.
  static constexpr double kForwardWeight = 1.0;
  static constexpr double kHealthyReward = 1.0;
  static constexpr double kControlWeight = 1e-3;
  static constexpr double kVelocityClip = 10.0;  // observed qvel clipped to +-10
  static constexpr double kResetNoise = 5e-3;    // qpos += U(+-5e-3), qvel = U(+-5e-3)

  // Sets name_, loads models/<name>.xml, frame_skip_ = 4, term_names_ {"forward", "healthy",
  // "control"} and the single-agent view (planar_full_view, qvel clipped to kVelocityClip).
  HealthyForwardRobot(const std::string& name, const RobotOptions& options);

  // A lower bound of one step's reward for actions in [-1, 1]: forward >= -backward_speed_bound
  // on average over an episode (the forward terms telescope to its x displacement / dt),
  // healthy >= 0, control <= kControlWeight * nu; so episode_length * -bound keeps an
  // episode's return non-negative.
  double min_reward_bound(double backward_speed_bound) const;

  // The subclass's healthy bounds on the state after a step.
  virtual bool is_healthy(const mjData* d) const = 0;

  void reset_state(mjData* d, Rng& rng) const override;
  // Robot::simulate, then terms[0] = forward, terms[1] = healthy, terms[2] = -control (all 0
  // if diverged).
  StepResult step_rules(mjData* d, const double* action, double* terms) const override;
};

}  // namespace mixme
