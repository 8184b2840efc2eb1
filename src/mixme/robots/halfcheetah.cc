#include "mixme/robots/halfcheetah.h"

#include <cmath>

#include "mixme/robots/forward_control_rules.h"
#include "mixme/robots/planar_views.h"
#include "mixme/robots/reset_noise.h"

namespace mixme {
namespace {

// Gymnasium HalfCheetah-v5 constants.
constexpr int kFrameSkip = 5;           // timestep 0.01 -> dt 0.05
constexpr double kForwardWeight = 1.0;  // forward_reward_weight
constexpr double kControlWeight = 0.1;  // ctrl_cost_weight
constexpr double kPositionNoise = 0.1;  // qpos += U(-0.1, 0.1)
constexpr double kVelocityNoise = 0.1;  // qvel = 0.1 N(0, 1)
// Largest average backward root speed (m/s) over an episode that min_reward_per_step allows
// for: twice the fastest backward gait measured (4.9 m/s over 300 steps, a random search plus
// (1+1)-ES over open-loop sinusoid controllers; docs/ROBOTS.md), rounded up.
constexpr double kBackwardSpeedBound = 10.0;

class HalfCheetah final : public ForwardControlRobot {
 public:
  explicit HalfCheetah(const RobotOptions& options)
      : ForwardControlRobot(kForwardWeight, kControlWeight) {
    load_model("halfcheetah.xml", options);
    name_ = "halfcheetah";
    frame_skip_ = kFrameSkip;
    term_names_ = {"forward", "control"};

    const mjModel* m = model_.get();
    // v5 observation: qpos[1:] (rootz, rooty, six joints) then qvel (all nine), unclipped.
    full_view_ = planar_full_view("halfcheetah", m);

    // MaMuJoCo chain bfoot - bshin - bthigh - fthigh - fshin - ffoot.
    graph_.nodes = {"bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"};
    graph_.hyperedges = {{"bfoot", "bshin"},
                         {"bshin", "bthigh"},
                         {"bthigh", "fthigh"},
                         {"fthigh", "fshin"},
                         {"fshin", "ffoot"}};
    graph_.partitions = {
        {"6x1", {{"bthigh"}, {"bshin"}, {"bfoot"}, {"fthigh"}, {"fshin"}, {"ffoot"}}},
        {"2x3", {{"bfoot", "bshin", "bthigh"}, {"ffoot", "fshin", "fthigh"}}},
    };
    graph_.default_partition = "6x1";
    graph_.categories = {{ObsField::kQpos, ObsField::kQvel}, {ObsField::kQpos}};
    // Root height and pitch, root velocities (x, z, pitch).
    graph_.globals = planar_root_globals();
    graph_.obsk = 1;

    set_feet({"bfoot", "ffoot"});
    set_leg({"fthigh", "fshin", "ffoot"});

    // One step's reward is forward - control with
    //   forward >= -kBackwardSpeedBound on average over an episode (the forward terms of an
    //            episode telescope to its x displacement / dt),
    //   control <= 0.1 * nu * 1^2 = 0.6 for actions in the ctrlrange [-1, 1] (policy outputs),
    // so min_reward_per_step = -10.6 and episode_length * 10.6 (3180 for 300 steps) keeps an
    // episode's return non-negative.
    min_reward_per_step_ =
        -(kForwardWeight * backward_bound(kBackwardSpeedBound) + kControlWeight * m->nu);
  }

 protected:
  void reset_state(mjData* d, Rng& rng) const override {
    mj_resetData(model_.get(), d);
    apply_reset_noise(model_.get(), d, rng, kPositionNoise, kVelocityNoise, VelocityNoise::kNormal);
  }
};

}  // namespace

std::unique_ptr<Robot> make_halfcheetah(const RobotOptions& options) {
  return std::make_unique<HalfCheetah>(options);
}

}  // namespace mixme
