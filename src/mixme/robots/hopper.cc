#include "mixme/robots/hopper.h"

#include <cmath>

#include "mixme/robots/healthy_forward_rules.h"
#include "mixme/robots/planar_views.h"

namespace mixme {
namespace {

// Gymnasium v5 Hopper-v5 constants (the weights: HealthyForwardRobot).
constexpr double kStateBound = 100.0;     // |qpos[2:]|, |qvel| < 100 while healthy
constexpr double kMinHealthyZ = 0.7;      // qpos[1] > 0.7
constexpr double kMaxHealthyAngle = 0.2;  // |qpos[2]| < 0.2
// Largest average backward speed (m/s) over an episode that min_reward_per_step allows for;
// see docs/ROBOTS.md ("Hopper", offsets) for the measurement behind it.
constexpr double kBackwardSpeedBound = 1.5;

class Hopper : public HealthyForwardRobot {
 public:
  explicit Hopper(const RobotOptions& options) : HealthyForwardRobot("hopper", options) {
    graph_.nodes = {"thigh_joint", "leg_joint", "foot_joint"};
    graph_.hyperedges = {{"foot_joint", "leg_joint"}, {"leg_joint", "thigh_joint"}};
    graph_.partitions = {{"3x1", {{"thigh_joint"}, {"leg_joint"}, {"foot_joint"}}}};
    graph_.default_partition = "3x1";
    graph_.categories = {{ObsField::kQpos, ObsField::kQvel}, {ObsField::kQpos}};
    // MaMuJoCo clips Hopper's joint velocities as Gymnasium clips the single-agent qvel.
    graph_.field_clip = {{ObsField::kQvel, kVelocityClip}};
    // Torso height and pitch, then the root velocities (x, z, pitch), clipped as observed.
    graph_.globals = planar_root_globals(kVelocityClip);

    set_feet({"foot"});
    set_leg({"foot_joint"});

    // control <= 1e-3 * nu * 1^2 = 0.003 for actions in the ctrlrange [-1, 1].
    min_reward_per_step_ = min_reward_bound(kBackwardSpeedBound);
  }

 protected:
  bool is_healthy(const mjData* d) const override {
    const mjModel* m = model_.get();
    bool healthy = d->qpos[1] > kMinHealthyZ && std::abs(d->qpos[2]) < kMaxHealthyAngle;
    for (int i = 2; i < m->nq; ++i) healthy = healthy && std::abs(d->qpos[i]) < kStateBound;
    for (int i = 0; i < m->nv; ++i) healthy = healthy && std::abs(d->qvel[i]) < kStateBound;
    return healthy;
  }
};

}  // namespace

std::unique_ptr<Robot> make_hopper(const RobotOptions& options) {
  return std::make_unique<Hopper>(options);
}

}  // namespace mixme
