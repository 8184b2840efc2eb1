#include "mixme/robots/healthy_forward_rules.h"

#include <algorithm>

#include "mixme/robots/planar_views.h"
#include "mixme/robots/reset_noise.h"

namespace mixme {

HealthyForwardRobot::HealthyForwardRobot(const std::string& name, const RobotOptions& options) {
  name_ = name;
  load_model(name + ".xml", options);
  frame_skip_ = 4;
  term_names_ = {"forward", "healthy", "control"};
  full_view_ = planar_full_view(name, model_.get(), kVelocityClip);
}

double HealthyForwardRobot::min_reward_bound(double backward_speed_bound) const {
  return -(backward_bound(backward_speed_bound) + kControlWeight * model_->nu);
}

void HealthyForwardRobot::reset_state(mjData* d, Rng& rng) const {
  mj_resetData(model_.get(), d);
  apply_reset_noise(model_.get(), d, rng, kResetNoise, kResetNoise, VelocityNoise::kUniform);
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
  terms[0] = kForwardWeight * (d->qpos[0] - x_before) / dt();
  terms[1] = healthy ? kHealthyReward : 0.0;
  terms[2] = -kControlWeight * control;
  result.reward = terms[0] + terms[1] + terms[2];
  result.terminated = !healthy;
  return result;
}

}  // namespace mixme
