#include "mixme/robots/walker2d.h"

#include <cmath>

#include "mixme/robots/healthy_forward_rules.h"
#include "mixme/robots/planar_views.h"

namespace mixme {
namespace {

// Gymnasium v5 Walker2d-v5 constants (the weights: HealthyForwardRobot).
constexpr double kMinHealthyZ = 0.8;  // 0.8 < qpos[1] < 2.0 while healthy
constexpr double kMaxHealthyZ = 2.0;
constexpr double kMaxHealthyAngle = 1.0;  // -1 < qpos[2] < 1
// Largest average backward speed (m/s) over an episode that min_reward_per_step allows for;
// see docs/ROBOTS.md ("Walker2d", offsets) for the measurement behind it.
constexpr double kBackwardSpeedBound = 3.0;

class Walker2d : public HealthyForwardRobot {
 public:
  explicit Walker2d(const RobotOptions& options) : HealthyForwardRobot("walker2d", options) {
    graph_.nodes = {"thigh_joint",      "leg_joint",      "foot_joint",
                    "thigh_left_joint", "leg_left_joint", "foot_left_joint"};
    graph_.hyperedges = {{"foot_joint", "leg_joint"},
                         {"leg_joint", "thigh_joint"},
                         {"thigh_joint", "thigh_left_joint"},
                         {"thigh_left_joint", "leg_left_joint"},
                         {"leg_left_joint", "foot_left_joint"}};
    // MaMuJoCo's "2x3": right leg | left leg, each listed foot, leg, thigh.
    graph_.partitions = {{"2x3",
                          {{"foot_joint", "leg_joint", "thigh_joint"},
                           {"foot_left_joint", "leg_left_joint", "thigh_left_joint"}}}};
    graph_.default_partition = "2x3";
    graph_.categories = {{ObsField::kQpos, ObsField::kQvel}, {ObsField::kQpos}};
    // Torso height and pitch, then the root velocities (x, z, pitch).
    graph_.globals = planar_root_globals();

    set_feet({"foot", "foot_left"});
    set_leg({"thigh_left_joint", "leg_left_joint", "foot_left_joint"});

    // control <= 1e-3 * nu * 1^2 = 0.006 for actions in the ctrlrange [-1, 1].
    min_reward_per_step_ = min_reward_bound(kBackwardSpeedBound);
  }

 protected:
  bool is_healthy(const mjData* d) const override {
    const double z = d->qpos[1];
    const double angle = d->qpos[2];
    return kMinHealthyZ < z && z < kMaxHealthyZ && std::abs(angle) < kMaxHealthyAngle;
  }
};

}  // namespace

std::unique_ptr<Robot> make_walker2d(const RobotOptions& options) {
  return std::make_unique<Walker2d>(options);
}

}  // namespace mixme
