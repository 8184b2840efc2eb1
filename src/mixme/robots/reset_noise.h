#pragma once
// Gymnasium's reset noise, which the robots' reset_state hooks share: uniform noise on every
// qpos coordinate, then uniform or Gaussian noise as every qvel coordinate.

#include <mujoco/mujoco.h>

#include "mixme/core/rng.h"

namespace mixme {

enum class VelocityNoise {
  kUniform,  // qvel[i] = U(-noise, noise)
  kNormal,   // qvel[i] = noise * N(0, 1)
};

// On the state in d (after mj_resetData or a keyframe): qpos[i] += U(-qpos_noise, qpos_noise)
// for every i, then every qvel[i] as `velocity` says, drawn from rng in that order; then
// mj_forward. Same draws, same bits as the loops it replaces.
void apply_reset_noise(const mjModel* m, mjData* d, Rng& rng, double qpos_noise, double qvel_noise,
                       VelocityNoise velocity);

}  // namespace mixme
