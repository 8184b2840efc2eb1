#include "mixme/robots/registry.h"

#include <functional>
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

using Factory = std::unique_ptr<Robot> (*)(const RobotOptions&);

const std::vector<std::pair<std::string, Factory>>& factories() {
  static const std::vector<std::pair<std::string, Factory>> kFactories = {
      {"ant", make_ant},
      {"halfcheetah", make_halfcheetah},
      {"hopper", make_hopper},
      {"walker2d", make_walker2d},
      {"humanoid", make_humanoid},
      {"manyagent_swimmer", make_manyagent_swimmer},
      {"manyagent_ant", make_manyagent_ant},
  };
  return kFactories;
}

}  // namespace

std::vector<std::string> robot_names() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : factories()) names.push_back(name);
  return names;
}

std::vector<std::string> sized_robot_examples(const std::string& name) {
  if (name == "manyagent_swimmer") return {"10x2", "2x2", "4x2", "8x2", "16x1"};
  if (name == "manyagent_ant") return {"2x3", "2x1", "4x1", "2x2", "4x2"};
  return {};
}

std::unique_ptr<Robot> make_robot(const std::string& name, const RobotOptions& options) {
  for (const auto& [known, factory] : factories()) {
    if (known == name) return factory(options);
  }
  fail_unknown("robot", name, robot_names());
}

}  // namespace mixme
