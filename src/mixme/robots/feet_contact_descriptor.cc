// Descriptor feet_contact (the default): entry i = fraction of the control steps taken in
// which the robot's event i happened (StepResult::event_mask bit i), in [0, 1].

#include <string>

#include "mixme/robots/descriptor.h"

namespace mixme {
namespace {

// Largest number of events StepResult::event_mask holds.
constexpr std::size_t kMaxEvents = 32;

std::string define(const Robot& robot, Descriptor* out) {
  const std::size_t events = robot.event_names().size();
  if (events == 0) return "has no feet or events";
  if (events > kMaxEvents) {
    return "has " + std::to_string(events) + " events, more than the 32 a step's event mask holds";
  }
  out->names = robot.event_names();
  out->low.assign(events, 0.0);
  out->high.assign(events, 1.0);
  out->state_size = events;  // steps with each event (exact integers in a double)
  return "";
}

void reset(const Descriptor& descriptor, const mjData*, double* state) {
  for (std::size_t f = 0; f < descriptor.state_size; ++f) state[f] = 0.0;
}

void step(const Descriptor& descriptor, const mjData*, const StepResult& result, double* state) {
  for (std::size_t f = 0; f < descriptor.state_size; ++f) state[f] += (result.event_mask >> f) & 1u;
}

void write(const Descriptor& descriptor, const double* state, int steps, double* out) {
  for (std::size_t f = 0; f < descriptor.state_size; ++f)
    out[f] = steps > 0 ? state[f] / steps : 0.0;
}

}  // namespace

extern const DescriptorDef kFeetContactDescriptor;
constinit const DescriptorDef kFeetContactDescriptor = {
    .name = "feet_contact",
    .help =
        "fraction of the steps in which each of the robot's events happened: a foot "
        "touching the floor (manyagent_swimmer: an agent's section bending left)",
    .define = define,
    .reset = reset,
    .step = step,
    .write = write};

}  // namespace mixme
