#pragma once
// Names -> robots.

#include <memory>
#include <string>
#include <vector>

#include "mixme/robots/robot.h"

namespace mixme {

// "ant", "halfcheetah", "hopper", "walker2d", "humanoid".
std::vector<std::string> robot_names();
// Throws InputError listing robot_names() if name is unknown.
std::unique_ptr<Robot> make_robot(const std::string& name, const RobotOptions& options = {});

}  // namespace mixme
