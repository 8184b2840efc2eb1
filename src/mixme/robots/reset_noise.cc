#include "mixme/robots/reset_noise.h"

namespace mixme {

void apply_reset_noise(const mjModel* m, mjData* d, Rng& rng, double qpos_noise, double qvel_noise,
                       VelocityNoise velocity) {
  for (int i = 0; i < m->nq; ++i) d->qpos[i] += rng.uniform(-qpos_noise, qpos_noise);
  for (int i = 0; i < m->nv; ++i) {
    d->qvel[i] = velocity == VelocityNoise::kUniform ? rng.uniform(-qvel_noise, qvel_noise)
                                                     : qvel_noise * rng.normal();
  }
  mj_forward(m, d);
}

}  // namespace mixme
