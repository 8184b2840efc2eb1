#pragma once
// Walker2d: models/walker2d.xml with Gymnasium v5 step rules (see docs/ROBOTS.md, "Walker2d").

#include <memory>

#include "mixme/robots/robot.h"

namespace mixme {

std::unique_ptr<Robot> make_walker2d(const RobotOptions& options);

}  // namespace mixme
