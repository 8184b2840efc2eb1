#pragma once
// ManyAgent Ant (MaMuJoCo's ManySegmentAnt): Gymnasium Ant-v5 rules on a chain of A*S torso
// segments, each with two legs, named by the partition "AxS" (options.partition; "" = "2x3").
// Descriptor: feet contact, every leg a foot.

#include <memory>

#include "mixme/robots/robot.h"

namespace mixme {

// Throws InputError if options.partition is not a valid "AxS" for this robot.
std::unique_ptr<Robot> make_manyagent_ant(const RobotOptions& options);

}  // namespace mixme
