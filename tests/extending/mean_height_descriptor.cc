// A test-only descriptor, added by docs/EXTENDING.md's "Add a descriptor" steps alone
// (compiled only into mixme_extending_tests): mean_torso_height, the main body's height
// averaged over the initial state and the state after each step that did not diverge,
// clipped to [0, 2] m.

#include <algorithm>
#include <string>

#include "mixme/robots/descriptor.h"

namespace mixme {
namespace {

constexpr double kMaxHeight = 2.0;

std::string define(const Robot& robot, Descriptor* out) {
  if (robot.main_body() < 1) return "has no main body";
  out->names = {"torso_height"};
  out->low = {0.0};
  out->high = {kMaxHeight};
  out->body = robot.main_body();
  out->state_size = 2;  // the sum of the heights and their count
  return "";
}

void reset(const Descriptor& descriptor, const mjData* d, double* state) {
  state[0] = d->xpos[3 * descriptor.body + 2];
  state[1] = 1.0;
}

void step(const Descriptor& descriptor, const mjData* d, const StepResult&, double* state) {
  state[0] += d->xpos[3 * descriptor.body + 2];
  state[1] += 1.0;
}

void write(const Descriptor& descriptor, const double* state, int, double* out) {
  out[0] = std::clamp(state[0] / state[1], descriptor.low[0], descriptor.high[0]);
}

}  // namespace

extern const DescriptorDef kMeanTorsoHeightDescriptor;
constinit const DescriptorDef kMeanTorsoHeightDescriptor = {
    .name = "mean_torso_height",
    .help = "the torso's height averaged over the episode, in [0, 2] m",
    .define = define,
    .reset = reset,
    .step = step,
    .write = write};

// Registered (in the library: one line in descriptor.cc's table).
const DescriptorRegistration kRegistration(kMeanTorsoHeightDescriptor);

}  // namespace mixme
