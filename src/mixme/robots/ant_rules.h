#pragma once
// Gymnasium Ant-v5's step rules, shared by Ant and ManyAgent Ant (MaMuJoCo runs Ant-v5 on its
// many-segment bodies): the constants, the reward terms and healthy termination of one control
// step, the reset noise, and AntV5Robot, the base class that steps and resets by them.

#include <mujoco/mujoco.h>

#include "mixme/robots/robot.h"

namespace mixme::ant_v5 {

constexpr double kForwardWeight = 1.0;
constexpr double kHealthyReward = 1.0;
constexpr double kControlWeight = 0.5;
constexpr double kContactWeight = 5e-4;
constexpr double kContactClip = 1.0;
constexpr double kMinHealthyZ = 0.2;
constexpr double kMaxHealthyZ = 1.0;
constexpr double kQposNoise = 0.1;  // qpos += U(-0.1, 0.1)
constexpr double kQvelNoise = 0.1;  // qvel = 0.1 N(0, 1)
constexpr int kTorso = 1;           // body id of the main body (v5's main_body)

// After Robot::simulate of a step that did not diverge: writes forward (torso x velocity from
// x_before), healthy (0.2 <= qpos[2] <= 1.0), control (-0.5 sum a^2) and contact (-5e-4
// sum clip(cfrc_ext, +-1)^2) into terms[0..3], their sum into result->reward and
// terminated = !healthy.
void step_terms(const mjModel* m, const mjData* d, const double* action, double x_before, double dt,
                StepResult* result, double* terms);

// Lower bound of one step's reward for actions in [-1, 1]: -(backward speed bound + 0.5 nu +
// 5e-4 x 6 (nbody - 1)) (each clipped cfrc_ext entry at most 1, the world row always 0).
double min_reward_per_step(const mjModel* m, double backward_speed_bound);

// A robot stepped by Ant-v5's rules: Robot::simulate, then step_terms (zero terms if the
// state diverged). The subclass loads the model and sets the views, feet and leg.
class AntV5Robot : public Robot {
 protected:
  StepResult step_rules(mjData* d, const double* action, double* terms) const final;

  // v5's reset noise on d's current state (qpos += U(-0.1, 0.1), qvel = 0.1 N(0, 1)), then
  // mj_forward.
  void add_reset_noise(mjData* d, Rng& rng) const;

  // v5's full view of the loaded model, named name_: qpos[2:] (all but the root x, y), qvel
  // and, with contact_forces, every body's cfrc_ext but the world's, clipped to +-1; it
  // drives every actuator.
  void set_v5_full_view(bool contact_forces);
};

}  // namespace mixme::ant_v5
