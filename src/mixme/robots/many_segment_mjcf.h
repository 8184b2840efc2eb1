#pragma once
// MJCF text of MaMuJoCo's many-segment bodies, generated from the segment count (the facts of
// Gymnasium-Robotics' many_segment_{swimmer,ant} templates, see docs/ROBOTS.md). Names the
// motors after their joints and the ant's lower-leg bodies "foot1_<s>", "foot2_<s>" (MaMuJoCo
// leaves them unnamed); names change no physics.

#include <string>

namespace mixme {

// A swimmer of `segments` >= 2 actuated joints rot0..rot<n-1> (n+1 capsules, the torso at the
// front), planar (slider1, slider2, rot root), in a viscous fluid; timestep 0.01, RK4.
std::string many_segment_swimmer_mjcf(int segments);

// An ant chain of `segments` >= 1 torsos torso_0..torso_<n-1>, each with two legs (joints
// hip1_<s>, ankle1_<s>, hip2_<s>, ankle2_<s>), a free root on torso_0; timestep 0.01, RK4.
std::string many_segment_ant_mjcf(int segments);

}  // namespace mixme
