#pragma once
// The physics integrators (config key robot.integrator), one entry each. The config key's
// help, its error for an unknown name, `mixme bench --integrator`, `mixme eval --integrator`
// and Python's integrator_names() are built from this table. To add one: append an entry.

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

namespace mixme {

struct IntegratorDef {
  const char* name;   // the config value
  const char* help;   // one line for help texts and docs
  int mj_integrator;  // the mjtIntegrator set on a loaded model; -1 keeps the model file's
};

// "default" keeps the model file's choice (as in Gymnasium: RK4 for Ant, Hopper, Walker2d and
// Humanoid, Euler for HalfCheetah); the rest are MuJoCo 2.2.2's mjtIntegrator values.
inline constexpr IntegratorDef kIntegratorTable[] = {
    {"default", "the model file's", -1},
    {"euler", "semi-implicit Euler, as Brax integrates", mjINT_EULER},
    {"rk4", "4th-order Runge-Kutta", mjINT_RK4},
    {"implicit", "implicit in velocity", mjINT_IMPLICIT},
};

// An integrator is its table entry.
using Integrator = const IntegratorDef*;
inline constexpr Integrator kModelIntegrator = &kIntegratorTable[0];

std::vector<std::string> integrator_names();  // table order
const char* integrator_name(Integrator integrator);
// "default (the model file's) | euler (...) | ..." for help texts.
std::string integrator_help();
// Throws InputError naming robot.integrator and the valid choices for an unknown name.
Integrator parse_integrator(const std::string& name);
// Sets m's integrator as the entry says.
void apply_integrator(Integrator integrator, mjModel* m);

}  // namespace mixme
