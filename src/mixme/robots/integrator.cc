#include "mixme/robots/integrator.h"

#include "mixme/core/error.h"

namespace mixme {

std::vector<std::string> integrator_names() {
  std::vector<std::string> names;
  for (const IntegratorDef& def : kIntegratorTable) names.push_back(def.name);
  return names;
}

const char* integrator_name(Integrator integrator) {
  return integrator ? integrator->name : "unknown";
}

std::string integrator_help() {
  std::string help;
  for (const IntegratorDef& def : kIntegratorTable) {
    if (!help.empty()) help += " | ";
    help += std::string(def.name) + " (" + def.help + ")";
  }
  return help;
}

Integrator parse_integrator(const std::string& name) {
  for (const IntegratorDef& def : kIntegratorTable) {
    if (name == def.name) return &def;
  }
  fail_unknown("robot.integrator", name, integrator_names());
}

void apply_integrator(Integrator integrator, mjModel* m) {
  if (integrator && integrator->mj_integrator >= 0) m->opt.integrator = integrator->mj_integrator;
}

}  // namespace mixme
