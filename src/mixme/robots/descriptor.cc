#include "mixme/robots/descriptor.h"

#include <cmath>

#include "mixme/core/error.h"

namespace mixme {
namespace {

// Largest number of events StepResult::event_mask holds.
constexpr std::size_t kMaxEvents = 32;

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

}  // namespace

std::vector<std::string> descriptor_kind_names() { return {"feet_contact", "final_xy"}; }

const char* descriptor_kind_name(DescriptorKind kind) {
  switch (kind) {
    case DescriptorKind::kFeetContact:
      return "feet_contact";
    case DescriptorKind::kFinalXy:
      return "final_xy";
  }
  return "unknown";
}

DescriptorKind parse_descriptor_kind(const std::string& name) {
  for (DescriptorKind kind : {DescriptorKind::kFeetContact, DescriptorKind::kFinalXy}) {
    if (name == descriptor_kind_name(kind)) return kind;
  }
  fail_unknown("descriptor", name, descriptor_kind_names());
}

Descriptor make_descriptor(const Robot& robot, DescriptorKind kind) {
  Descriptor d;
  d.kind = kind;
  switch (kind) {
    case DescriptorKind::kFeetContact:
      if (robot.event_names().empty()) {
        throw InputError("descriptor feet_contact: robot '" + robot.name() +
                         "' has no feet or events; use descriptor final_xy");
      }
      if (robot.event_names().size() > kMaxEvents) {
        throw InputError("descriptor feet_contact: robot '" + robot.name() + "' has " +
                         std::to_string(robot.event_names().size()) +
                         " events, more than the 32 a step's event mask holds");
      }
      d.names = robot.event_names();
      d.low.assign(d.dim(), 0.0);
      d.high.assign(d.dim(), 1.0);
      break;
    case DescriptorKind::kFinalXy:
      if (!translates_in_xy(robot.model(), robot.main_body())) {
        throw InputError("descriptor final_xy: robot '" + robot.name() +
                         "' does not move in the x-y plane (its torso has no free joint nor "
                         "slide joints along x and y); use descriptor feet_contact, or an "
                         "x-y robot: ant, humanoid, manyagent_ant, manyagent_swimmer");
      }
      d.names = {"x", "y"};
      d.low.assign(2, -kFinalXyBound);
      d.high.assign(2, kFinalXyBound);
      d.body = robot.main_body();
      break;
  }
  return d;
}

}  // namespace mixme
