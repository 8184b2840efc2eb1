#pragma once
// Feet contact with the floor. A foot touches when any active contact (one MuJoCo turns into
// a constraint: within the geoms' margin, not in their gap) in d->contact[0..ncon) joins one
// of the foot body's geoms and a geom of the world body (body 0, the floor).
// Robot::simulate ORs this over the substeps of a control step, so a control step counts as
// "in contact" for a foot if it touched at any substep; the descriptor is the fraction of
// control steps with contact, averaged over the steps actually taken.

#include <mujoco/mujoco.h>

#include <vector>

namespace mixme {

// Bit f is set if foot_bodies[f] touches the floor in d's current contacts.
unsigned feet_touching_floor(const mjModel* m, const mjData* d,
                             const std::vector<int>& foot_bodies);

}  // namespace mixme
