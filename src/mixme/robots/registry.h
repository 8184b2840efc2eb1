#pragma once
// Names -> robots: one entry (RobotDef) per robot. `mixme envs`, the config's `env`, the
// generic robot tests, Python's robot_names() and every message listing the robots are built
// from it. To add a robot: its files and one line in the table (registry.cc), or
// register_robot from outside the library (docs/EXTENDING.md).

#include <memory>
#include <string>
#include <vector>

#include "mixme/robots/robot.h"

namespace mixme {

struct RobotDef {
  const char* name;
  std::unique_ptr<Robot> (*make)(const RobotOptions& options);
  // A many-agent robot's body is sized by its partition: a few partitions ("AxS"), its
  // default first, that `mixme envs` shows and the generic robot tests cover. Empty for a
  // robot with a fixed body.
  std::vector<std::string> sized_examples = {};
};

// The table's robots in order ("ant", "halfcheetah", "hopper", "walker2d", "humanoid", then
// the many-agent robots "manyagent_swimmer", "manyagent_ant", sized by
// RobotOptions::partition), then the registered ones in registration order.
std::vector<std::string> robot_names();
// The entry's sized_examples; empty for an unknown name.
std::vector<std::string> sized_robot_examples(const std::string& name);
// Throws InputError listing robot_names() if name is unknown.
std::unique_ptr<Robot> make_robot(const std::string& name, const RobotOptions& options = {});

// Adds a robot defined outside the library (a program's own, or tests/extending/). Call
// before any config is read, typically from a RobotRegistration at namespace scope; not
// thread-safe. Throws std::logic_error if the name is taken.
void register_robot(RobotDef def);
struct RobotRegistration {
  explicit RobotRegistration(RobotDef def) { register_robot(std::move(def)); }
};

}  // namespace mixme
