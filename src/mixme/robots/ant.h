#pragma once
// Ant: models/ant.xml with Gymnasium v5 step rules (see docs/ROBOTS.md, "Ant").

#include <memory>

#include "mixme/robots/robot.h"

namespace mixme {

std::unique_ptr<Robot> make_ant(const RobotOptions& options);

}  // namespace mixme
