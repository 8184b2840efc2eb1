#include "mixme/robots/ant.h"

#include <cmath>

#include "mixme/core/error.h"
#include "mixme/robots/ant_rules.h"

namespace mixme {
namespace {

// Gymnasium Ant-v5's constants and step rules: ant_rules.h.
// Largest average backward torso speed (m/s) over an episode that min_reward_per_step allows
// for; see docs/ROBOTS.md ("Ant", offsets) for the measurement behind it.
constexpr double kBackwardSpeedBound = 2.0;

class Ant : public ant_v5::AntV5Robot {
 public:
  explicit Ant(const RobotOptions& options) {
    name_ = "ant";
    load_model("ant.xml", options);
    frame_skip_ = 5;
    term_names_ = {"forward", "healthy", "control", "contact"};
    // The contact cost is part of the v5 reward whether or not the observation has cfrc_ext.
    reward_reads_contact_forces_ = true;
    const mjModel* m = model_.get();
    init_key_ = mj_name2id(m, mjOBJ_KEY, "init");
    if (init_key_ < 0) throw InputError("ant.xml: missing keyframe 'init' (the initial pose)");

    set_v5_full_view(options.contact_forces);

    graph_.nodes = {"hip_1", "ankle_1", "hip_2", "ankle_2", "hip_3", "ankle_3", "hip_4", "ankle_4"};
    graph_.hyperedges = {{"hip_1", "ankle_1"},
                         {"hip_2", "ankle_2"},
                         {"hip_3", "ankle_3"},
                         {"hip_4", "ankle_4"},
                         {"hip_1", "hip_2", "hip_3", "hip_4"}};
    graph_.partitions = {
        {"4x2",
         {{"hip_1", "ankle_1"}, {"hip_2", "ankle_2"}, {"hip_3", "ankle_3"}, {"hip_4", "ankle_4"}}},
        // MaMuJoCo's "2x4": neighbouring legs together, front (1, 2) | back (3, 4).
        {"2x4",
         {{"hip_1", "ankle_1", "hip_2", "ankle_2"}, {"hip_3", "ankle_3", "hip_4", "ankle_4"}}},
        // MaMuJoCo's "2x4d": diagonal legs together, (1, 3) | (2, 4).
        {"2x4d",
         {{"hip_1", "ankle_1", "hip_3", "ankle_3"}, {"hip_2", "ankle_2", "hip_4", "ankle_4"}}},
        {"8x1",
         {{"hip_1"},
          {"ankle_1"},
          {"hip_2"},
          {"ankle_2"},
          {"hip_3"},
          {"ankle_3"},
          {"hip_4"},
          {"ankle_4"}}}};
    graph_.default_partition = "4x2";
    graph_.categories = {{ObsField::kQpos, ObsField::kQvel}, {ObsField::kQpos}};
    // Torso height and orientation quaternion, then its linear and angular velocity.
    for (int i = 2; i < 7; ++i) graph_.globals.push_back({ObsField::kQpos, i});
    for (int i = 0; i < 6; ++i) graph_.globals.push_back({ObsField::kQvel, i});

    set_feet({"front_left_foot", "front_right_foot", "back_foot", "right_back_foot"});
    set_leg({"hip_4", "ankle_4"});

    // One step's reward is forward + healthy - control - contact with
    //   forward >= -kBackwardSpeedBound on average over an episode (the forward terms of an
    //            episode telescope to its x displacement / dt),
    //   healthy >= 0,
    //   control <= 0.5 * nu * 1^2 = 4 for actions in the ctrlrange [-1, 1] (policy outputs),
    //   contact <= 5e-4 * 6 * (nbody - 1) * 1^2 = 0.039 (each clipped entry is at most 1; the
    //              world row of cfrc_ext is always 0),
    // so episode_length * -min_reward_per_step keeps an episode's return non-negative.
    min_reward_per_step_ = ant_v5::min_reward_per_step(m, backward_bound(kBackwardSpeedBound));
  }

 protected:
  void reset_state(mjData* d, Rng& rng) const override {
    mj_resetDataKeyframe(model_.get(), d, init_key_);
    add_reset_noise(d, rng);
  }

 private:
  int init_key_ = -1;
};

}  // namespace

std::unique_ptr<Robot> make_ant(const RobotOptions& options) {
  return std::make_unique<Ant>(options);
}

}  // namespace mixme
