#pragma once
// ManyAgent Swimmer (MaMuJoCo's ManySegmentSwimmer): Gymnasium Swimmer-v5 rules on a chain of
// A*S segments named by the partition "AxS" (options.partition; "" = "10x2"). Footless: its
// descriptor is, per agent, the fraction of control steps in which the agent's section bends
// left (docs/ROBOTS.md, "ManyAgent Swimmer").

#include <memory>

#include "mixme/robots/robot.h"

namespace mixme {

// Throws InputError if options.partition is not a valid "AxS" for this robot.
std::unique_ptr<Robot> make_manyagent_swimmer(const RobotOptions& options);

}  // namespace mixme
