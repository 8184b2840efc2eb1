#pragma once
// Feet contact with the floor. A foot touches when any active contact joins one of the
// foot body's geoms and a geom of the world body (the floor).

#include <mujoco/mujoco.h>

#include <vector>

namespace mixme {

// Bit f is set if foot_bodies[f] touches the floor in d's current contacts.
unsigned feet_touching_floor(const mjModel* m, const mjData* d, const std::vector<int>& foot_bodies);

}  // namespace mixme
