#pragma once
// The step rules HalfCheetah-v5 and Swimmer-v5 share: reward = forward - control, with
// forward = forward_weight x the x velocity of the root slide (qpos[0]) over the control step
// and control = control_weight x sum a^2; no termination but divergence.

#include <mujoco/mujoco.h>

#include "mixme/robots/robot.h"

namespace mixme {

// A robot stepped by these rules; term_names() must be {"forward", "control"}. The subclass
// loads the model and sets the views, feet and leg; it may extend step_rules() (descriptor
// events).
class ForwardControlRobot : public Robot {
 protected:
  // Robot::simulate, then terms[0] = forward, terms[1] = -control (both 0 if diverged).
  StepResult step_rules(mjData* d, const double* action, double* terms) const override;

  ForwardControlRobot(double forward_weight, double control_weight)
      : forward_weight_(forward_weight), control_weight_(control_weight) {}

 private:
  double forward_weight_;
  double control_weight_;
};

}  // namespace mixme
