#include "mixme/robots/registry.h"

#include <stdexcept>
#include <utility>

#include "mixme/core/error.h"
#include "mixme/robots/ant.h"
#include "mixme/robots/halfcheetah.h"
#include "mixme/robots/hopper.h"
#include "mixme/robots/humanoid.h"
#include "mixme/robots/manyagent_ant.h"
#include "mixme/robots/manyagent_swimmer.h"
#include "mixme/robots/walker2d.h"

namespace mixme {
namespace {

// The robots, then the registered ones. Append only: the order is the one users see.
std::vector<RobotDef>& table() {
  static std::vector<RobotDef> robots = {
      {"ant", make_ant},
      {"halfcheetah", make_halfcheetah},
      {"hopper", make_hopper},
      {"walker2d", make_walker2d},
      {"humanoid", make_humanoid},
      {"manyagent_swimmer", make_manyagent_swimmer, {"10x2", "2x2", "4x2", "8x2", "16x1"}},
      {"manyagent_ant", make_manyagent_ant, {"2x3", "2x1", "4x1", "2x2", "4x2"}},
  };
  return robots;
}

const RobotDef* find(const std::string& name) {
  for (const RobotDef& def : table()) {
    if (name == def.name) return &def;
  }
  return nullptr;
}

}  // namespace

std::vector<std::string> robot_names() {
  std::vector<std::string> names;
  for (const RobotDef& def : table()) names.push_back(def.name);
  return names;
}

std::vector<std::string> sized_robot_examples(const std::string& name) {
  const RobotDef* def = find(name);
  return def ? def->sized_examples : std::vector<std::string>{};
}

std::unique_ptr<Robot> make_robot(const std::string& name, const RobotOptions& options) {
  if (const RobotDef* def = find(name)) return def->make(options);
  fail_unknown("robot", name, robot_names());
}

void register_robot(RobotDef def) {
  if (find(def.name)) {
    throw std::logic_error(std::string("robot '") + def.name + "' is registered twice");
  }
  table().push_back(std::move(def));
}

}  // namespace mixme
