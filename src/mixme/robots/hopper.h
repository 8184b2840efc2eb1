#pragma once
// Hopper: models/hopper.xml with Gymnasium v5 step rules (see docs/ROBOTS.md, "Hopper").

#include <memory>

#include "mixme/robots/robot.h"

namespace mixme {

std::unique_ptr<Robot> make_hopper(const RobotOptions& options);

}  // namespace mixme
