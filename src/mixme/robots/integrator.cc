#include "mixme/robots/integrator.h"

#include "mixme/core/error.h"
#include "mixme/core/name_table.h"

namespace mixme {

std::vector<std::string> integrator_names() { return table_names(kIntegratorTable); }

const char* integrator_name(Integrator integrator) {
  return integrator ? integrator->name : "unknown";
}

std::string integrator_help() { return table_help(kIntegratorTable); }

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
