#pragma once
// Changes to the physics for the generalisation study, applied to a robot's own model copy.

namespace mixme {

struct Perturbation {
  double gravity = 1.0;       // multiplies gravity (all components)
  double leg_strength = 1.0;  // multiplies the gear of the robot's dysfunction-leg actuators
  bool is_identity() const { return gravity == 1.0 && leg_strength == 1.0; }
};

}  // namespace mixme
