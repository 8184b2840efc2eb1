#include "mixme/robots/registry.h"

#include <functional>
#include <utility>

#include "mixme/core/error.h"
#include "mixme/robots/ant.h"
#include "mixme/robots/halfcheetah.h"
#include "mixme/robots/hopper.h"
#include "mixme/robots/humanoid.h"
#include "mixme/robots/walker2d.h"

namespace mixme {
namespace {

using Factory = std::unique_ptr<Robot> (*)(const RobotOptions&);

const std::vector<std::pair<std::string, Factory>>& factories() {
  static const std::vector<std::pair<std::string, Factory>> kFactories = {
      {"ant", make_ant},           {"halfcheetah", make_halfcheetah}, {"hopper", make_hopper},
      {"walker2d", make_walker2d}, {"humanoid", make_humanoid},
  };
  return kFactories;
}

}  // namespace

std::vector<std::string> robot_names() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : factories()) names.push_back(name);
  return names;
}

std::unique_ptr<Robot> make_robot(const std::string& name, const RobotOptions& options) {
  for (const auto& [known, factory] : factories()) {
    if (known == name) return factory(options);
  }
  fail_unknown("robot", name, robot_names());
}

}  // namespace mixme
