#pragma once
// Humanoid (Gymnasium v5 rules): 3D biped with 17 motors, rewarded for forward speed of its
// centre of mass and for staying up (1 < torso z < 2); terminates when it falls.

#include <memory>

#include "mixme/robots/robot.h"

namespace mixme {

std::unique_ptr<Robot> make_humanoid(const RobotOptions& options);

// Mass-weighted mean of the bodies' inertial frame x positions (d->xipos), as Gymnasium's
// mass_center(); d must have been through mj_kinematics (any mj_forward / mj_step does it).
double humanoid_mass_center_x(const mjModel* m, const mjData* d);

}  // namespace mixme
