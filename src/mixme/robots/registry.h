#pragma once
// Names -> robots.

#include <memory>
#include <string>
#include <vector>

#include "mixme/robots/robot.h"

namespace mixme {

// "ant", "halfcheetah", "hopper", "walker2d", "humanoid", then the many-agent robots
// "manyagent_swimmer", "manyagent_ant" (sized by RobotOptions::partition).
std::vector<std::string> robot_names();
// A many-agent robot's body is sized by its partition: a few partitions ("AxS"), its default
// first, that `mixme envs` shows and the generic robot tests cover. Empty for a robot with a
// fixed body.
std::vector<std::string> sized_robot_examples(const std::string& name);
// Throws InputError listing robot_names() if name is unknown.
std::unique_ptr<Robot> make_robot(const std::string& name, const RobotOptions& options = {});

}  // namespace mixme
