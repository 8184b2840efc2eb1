#pragma once
// The step rules Hopper-v5 and Walker2d-v5 share: reward = forward + healthy - control, with
// forward = forward_weight x the x velocity of the root slide (qpos[0]) over the control step,
// healthy = healthy_reward while the state after the step is healthy (else 0) and
// control = control_weight x sum a^2; the episode terminates when the state is unhealthy.
// Reset: qpos0 + U(+-reset_noise) and qvel = U(+-reset_noise).

#include <mujoco/mujoco.h>

#include "mixme/core/rng.h"
#include "mixme/robots/robot.h"

namespace mixme {

// A robot stepped by these rules; term_names() must be {"forward", "healthy", "control"}. The
// subclass loads the model, sets the views, feet and leg, and says what healthy means.
class HealthyForwardRobot : public Robot {
 protected:
  HealthyForwardRobot(double forward_weight, double healthy_reward, double control_weight,
                      double reset_noise)
      : forward_weight_(forward_weight),
        healthy_reward_(healthy_reward),
        control_weight_(control_weight),
        reset_noise_(reset_noise) {}

  // The subclass's healthy bounds on the state after a step.
  virtual bool is_healthy(const mjData* d) const = 0;

  void reset_state(mjData* d, Rng& rng) const override;
  // Robot::simulate, then terms[0] = forward, terms[1] = healthy, terms[2] = -control (all 0
  // if diverged).
  StepResult step_rules(mjData* d, const double* action, double* terms) const override;

 private:
  double forward_weight_;
  double healthy_reward_;
  double control_weight_;
  double reset_noise_;
};

}  // namespace mixme
