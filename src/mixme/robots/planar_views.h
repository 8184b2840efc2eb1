#pragma once
// The views shared by Gymnasium's planar robots (Hopper, Walker2d, HalfCheetah): the root's
// x position is never observed; the root is (x, z, pitch).

#include <mujoco/mujoco.h>

#include <limits>
#include <string>
#include <vector>

#include "mixme/robots/observation.h"

namespace mixme {

inline constexpr double kNoClip = std::numeric_limits<double>::infinity();

// The single-agent (v5) view: qpos[1:], every qvel clipped to +-velocity_clip, every actuator.
AgentView planar_full_view(const std::string& name, const mjModel* m,
                           double velocity_clip = kNoClip);

// MaMuJoCo's global observations: torso height and pitch (qpos 1, 2), then the root
// velocities x, z, pitch (qvel 0..2) clipped to +-velocity_clip.
std::vector<ObsSource> planar_root_globals(double velocity_clip = kNoClip);

}  // namespace mixme
