#include "mixme/robots/forward_control_rules.h"

namespace mixme {

StepResult ForwardControlRobot::step_rules(mjData* d, const double* action, double* terms) const {
  const mjModel* m = model_.get();
  const double x_before = d->qpos[0];
  StepResult result = simulate(d, action);
  if (result.diverged) {
    terms[0] = terms[1] = 0.0;
    return result;
  }
  double action_norm2 = 0.0;
  for (int i = 0; i < m->nu; ++i) action_norm2 += action[i] * action[i];
  terms[0] = forward_weight_ * (d->qpos[0] - x_before) / dt();
  terms[1] = -control_weight_ * action_norm2;
  result.reward = terms[0] + terms[1];
  return result;
}

}  // namespace mixme
