#pragma once
// The behaviour descriptor of an episode, chosen by name (config key `descriptor`):
//   feet_contact (default): entry i = fraction of the control steps taken in which the
//     robot's event i happened (StepResult::event_mask bit i; foot i touched the floor, for
//     robots with feet), in [0, 1];
//   final_xy: the main body's (torso's) x-y position after the last step taken, clipped to
//     [-30, 30]^2, QDax's XYPositionWrapper of its "omni" tasks (ant_omni, humanoid_omni).
// The descriptor is a part of the task, not of the robot: any robot with events has
// feet_contact, any robot whose torso moves in the x-y plane has final_xy.

#include <cstddef>
#include <string>
#include <vector>

#include "mixme/robots/robot.h"

namespace mixme {

enum class DescriptorKind { kFeetContact, kFinalXy };
std::vector<std::string> descriptor_kind_names();  // "feet_contact", "final_xy"
const char* descriptor_kind_name(DescriptorKind kind);
// Throws InputError naming the key `descriptor` and the valid choices for an unknown name.
DescriptorKind parse_descriptor_kind(const std::string& name);

// QDax's bounds of the omni tasks' final x-y position (XYPositionWrapper minval / maxval).
inline constexpr double kFinalXyBound = 30.0;

// One robot's descriptor: its entries' names and bounds, and what the episode runner reads.
struct Descriptor {
  DescriptorKind kind = DescriptorKind::kFeetContact;
  std::vector<std::string> names;  // feet_contact: the robot's event names; final_xy: x, y
  std::vector<double> low;         // per entry; the archive's default bounds
  std::vector<double> high;
  int body = -1;  // final_xy: the body whose x-y position is read (Robot::main_body())

  std::size_t dim() const { return names.size(); }
};

// Throws InputError if the robot cannot provide it: feet_contact needs events (at most 32),
// final_xy a main body that translates in x and y (a free joint, or slide joints along both;
// hopper, walker2d and halfcheetah move in the x-z plane).
Descriptor make_descriptor(const Robot& robot, DescriptorKind kind);

}  // namespace mixme
