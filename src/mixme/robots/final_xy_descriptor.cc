// Descriptor final_xy: the main body's (torso's) x-y position after the last step that did
// not diverge (the initial one before any), clipped to [-30, 30]^2: QDax's
// XYPositionWrapper of its omni tasks (ant_omni, humanoid_omni).

#include <algorithm>
#include <cmath>
#include <string>

#include "mixme/robots/descriptor.h"

namespace mixme {
namespace {

// QDax's bounds of the omni tasks' final x-y position (XYPositionWrapper minval / maxval).
constexpr double kFinalXyBound = 30.0;

// True if body's joints let it translate along both x and y: a free joint, or slide joints
// whose axes span the x-y plane.
bool translates_in_xy(const mjModel* m, int body) {
  bool along_x = false, along_y = false;
  for (int j = m->body_jntadr[body]; j >= 0 && j < m->body_jntadr[body] + m->body_jntnum[body];
       ++j) {
    if (m->jnt_type[j] == mjJNT_FREE) return true;
    if (m->jnt_type[j] != mjJNT_SLIDE) continue;
    const mjtNum* axis = m->jnt_axis + 3 * j;
    along_x |= std::abs(axis[0]) > 1e-9;
    along_y |= std::abs(axis[1]) > 1e-9;
  }
  return along_x && along_y;
}

std::string define(const Robot& robot, Descriptor* out) {
  if (!translates_in_xy(robot.model(), robot.main_body())) {
    return "does not move in the x-y plane (its torso has no free joint nor slide joints "
           "along x and y)";
  }
  out->names = {"x", "y"};
  out->low.assign(2, -kFinalXyBound);
  out->high.assign(2, kFinalXyBound);
  out->body = robot.main_body();
  out->state_size = 2;  // the last x-y position
  return "";
}

void read_position(const Descriptor& descriptor, const mjData* d, double* state) {
  const mjtNum* p = d->xpos + 3 * descriptor.body;
  state[0] = p[0];
  state[1] = p[1];
}

void step(const Descriptor& descriptor, const mjData* d, const StepResult&, double* state) {
  read_position(descriptor, d, state);
}

void write(const Descriptor& descriptor, const double* state, int, double* out) {
  for (int k = 0; k < 2; ++k) out[k] = std::clamp(state[k], descriptor.low[k], descriptor.high[k]);
}

}  // namespace

extern const DescriptorDef kFinalXyDescriptor;
constinit const DescriptorDef kFinalXyDescriptor = {
    .name = "final_xy",
    .help = "the torso's final x-y position in [-30, 30]^2, QDax's omni tasks",
    .define = define,
    .reset = read_position,
    .step = step,
    .write = write};

}  // namespace mixme
