#include "mixme/robots/healthy_forward_rules.h"

#include <algorithm>

namespace mixme {

void HealthyForwardRobot::reset_state(mjData* d, Rng& rng) const {
  const mjModel* m = model_.get();
  mj_resetData(m, d);
  for (int i = 0; i < m->nq; ++i) d->qpos[i] += rng.uniform(-reset_noise_, reset_noise_);
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = rng.uniform(-reset_noise_, reset_noise_);
  mj_forward(m, d);
}

StepResult HealthyForwardRobot::step_rules(mjData* d, const double* action, double* terms) const {
  const mjModel* m = model_.get();
  const double x_before = d->qpos[0];
  StepResult result = simulate(d, action);
  if (result.diverged) {
    std::fill(terms, terms + 3, 0.0);
    return result;
  }
  double control = 0.0;
  for (int i = 0; i < m->nu; ++i) control += action[i] * action[i];
  const bool healthy = is_healthy(d);
  terms[0] = forward_weight_ * (d->qpos[0] - x_before) / dt();
  terms[1] = healthy ? healthy_reward_ : 0.0;
  terms[2] = -control_weight_ * control;
  result.reward = terms[0] + terms[1] + terms[2];
  result.terminated = !healthy;
  return result;
}

}  // namespace mixme
