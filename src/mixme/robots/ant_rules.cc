#include "mixme/robots/ant_rules.h"

#include <algorithm>

#include "mixme/robots/reset_noise.h"

namespace mixme::ant_v5 {

void step_terms(const mjModel* m, const mjData* d, const double* action, double x_before, double dt,
                StepResult* result, double* terms) {
  double control = 0.0;
  for (int i = 0; i < m->nu; ++i) control += action[i] * action[i];
  double contact = 0.0;
  for (int i = 0; i < 6 * m->nbody; ++i) {
    const double f = std::clamp(d->cfrc_ext[i], -kContactClip, kContactClip);
    contact += f * f;
  }
  const double z = d->qpos[2];
  const bool healthy = kMinHealthyZ <= z && z <= kMaxHealthyZ;
  terms[0] = kForwardWeight * (d->xpos[3 * kTorso] - x_before) / dt;
  terms[1] = healthy ? kHealthyReward : 0.0;
  terms[2] = -kControlWeight * control;
  terms[3] = -kContactWeight * contact;
  result->reward = terms[0] + terms[1] + terms[2] + terms[3];
  result->terminated = !healthy;
}

double min_reward_per_step(const mjModel* m, double backward_speed_bound) {
  return -(backward_speed_bound + kControlWeight * m->nu +
           kContactWeight * 6 * (m->nbody - 1) * kContactClip * kContactClip);
}

StepResult AntV5Robot::step_rules(mjData* d, const double* action, double* terms) const {
  const double x_before = d->xpos[3 * kTorso];
  StepResult result = simulate(d, action);
  if (result.diverged) {
    std::fill(terms, terms + 4, 0.0);
    return result;
  }
  step_terms(model_.get(), d, action, x_before, dt(), &result, terms);
  return result;
}

void AntV5Robot::add_reset_noise(mjData* d, Rng& rng) const {
  apply_reset_noise(model_.get(), d, rng, kQposNoise, kQvelNoise, VelocityNoise::kNormal);
}

void AntV5Robot::set_v5_full_view(bool contact_forces) {
  const mjModel* m = model_.get();
  full_view_.name = name_;
  for (int i = 2; i < m->nq; ++i) full_view_.observation.push_back({ObsField::kQpos, i});
  for (int i = 0; i < m->nv; ++i) full_view_.observation.push_back({ObsField::kQvel, i});
  if (contact_forces) {
    for (int i = 6; i < 6 * m->nbody; ++i)
      full_view_.observation.push_back({ObsField::kCfrcExt, i, kContactClip});
  }
  for (int a = 0; a < m->nu; ++a) full_view_.actuators.push_back(a);
}

}  // namespace mixme::ant_v5
