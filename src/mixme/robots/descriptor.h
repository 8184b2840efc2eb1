#pragma once
// The behaviour descriptor of an episode, chosen by name (config key `descriptor`), one
// table entry (DescriptorDef) each; the built-in ones are
//   feet_contact (default, feet_contact_descriptor.cc): entry i = fraction of the control
//     steps taken in which the robot's event i happened (StepResult::event_mask bit i; foot
//     i touched the floor, for robots with feet), in [0, 1];
//   final_xy (final_xy_descriptor.cc): the main body's (torso's) x-y position after the last
//     step taken, clipped to [-30, 30]^2, QDax's XYPositionWrapper of its "omni" tasks
//     (ant_omni, humanoid_omni).
// The descriptor is a part of the task, not of the robot: any robot with events has
// feet_contact, any robot whose torso moves in the x-y plane has final_xy. The config key's
// help and error, `mixme envs`, Python's descriptor_names() and the episode runner
// (rollout/episode_runner.h) all go through the table. To add a descriptor: one file with
// its entry and one line in the table (descriptor.cc), docs/EXTENDING.md.

#include <mujoco/mujoco.h>

#include <cstddef>
#include <string>
#include <vector>

#include "mixme/robots/robot.h"

namespace mixme {

struct DescriptorDef;
// A descriptor kind is its table entry.
using DescriptorKind = const DescriptorDef*;

// One robot's descriptor: its entries' names and bounds, and what the episode runner keeps.
struct Descriptor {
  DescriptorKind kind = nullptr;
  std::vector<std::string>
      names;                // one per entry: feet_contact: the robot's events; final_xy: x, y
  std::vector<double> low;  // per entry; the archive's default bounds
  std::vector<double> high;
  int body = -1;               // the body it reads, if any (final_xy: Robot::main_body())
  std::size_t state_size = 0;  // doubles the episode runner keeps for it per episode

  std::size_t dim() const { return names.size(); }
};

// What the table records about one descriptor. The functions are called by the episode
// runner on its own state (state_size doubles, no allocation); they must be deterministic
// functions of their arguments.
struct DescriptorDef {
  const char* name;  // the config value of `descriptor`
  const char* help;  // one line: the key's help, the `mixme envs` footer
  // Fills out's names, low, high, state_size (and body if it reads one) for robot. Returns ""
  // or, if the robot cannot provide it, why (read after "robot '<name>' ").
  std::string (*define)(const Robot& robot, Descriptor* out);
  // A new episode from the initial state d (mj_forward done): state[0 .. state_size).
  void (*reset)(const Descriptor& descriptor, const mjData* d, double* state);
  // After each control step that did not diverge, d and result of that step.
  void (*step)(const Descriptor& descriptor, const mjData* d, const StepResult& result,
               double* state);
  // The value of the episode so far into out[0 .. dim()); steps = control steps taken (a
  // diverged one included, 0 before the first).
  void (*write)(const Descriptor& descriptor, const double* state, int steps, double* out);
};

// Every descriptor: the built-in table in order, then those registered from outside the
// library (register_descriptor), in registration order.
std::vector<DescriptorKind> descriptor_table();
std::vector<std::string> descriptor_kind_names();  // descriptor_table() order
const char* descriptor_kind_name(DescriptorKind kind);
// "feet_contact (<help>) | final_xy (<help>) | ..." for help texts.
std::string descriptor_kind_help();
// The default (the table's first entry): feet_contact.
DescriptorKind default_descriptor_kind();
// Throws InputError naming the key `descriptor` and the valid choices for an unknown name.
DescriptorKind parse_descriptor_kind(const std::string& name);

// Adds a descriptor defined outside the library (a program's own, or tests/extending/).
// Call before any config is read, typically from a DescriptorRegistration at namespace
// scope; not thread-safe. Throws std::logic_error if the name is taken.
void register_descriptor(const DescriptorDef& def);
struct DescriptorRegistration {
  explicit DescriptorRegistration(const DescriptorDef& def) { register_descriptor(def); }
};

// The robots of robot_names() that provide kind (built with default options).
std::vector<std::string> robots_providing(DescriptorKind kind);
// kind's descriptor of robot. Throws InputError if the robot cannot provide it, with the
// reason, the descriptors the robot provides and the robots that provide kind.
Descriptor make_descriptor(const Robot& robot, DescriptorKind kind);
// The same without the message: true and *out filled if robot provides kind.
bool try_make_descriptor(const Robot& robot, DescriptorKind kind, Descriptor* out);

}  // namespace mixme
