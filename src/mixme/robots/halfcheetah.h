#pragma once
// HalfCheetah (Gymnasium v5 rules): planar runner with six motors, rewarded for forward speed
// of the root, never terminates except on a non-finite state.

#include <memory>

#include "mixme/robots/robot.h"

namespace mixme {

std::unique_ptr<Robot> make_halfcheetah(const RobotOptions& options);

}  // namespace mixme
