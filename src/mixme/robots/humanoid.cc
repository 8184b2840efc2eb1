#include "mixme/robots/humanoid.h"

#include <algorithm>
#include <cmath>

#include "mixme/robots/reset_noise.h"

namespace mixme {
namespace {

// Gymnasium Humanoid-v5 constants.
constexpr int kFrameSkip = 5;             // timestep 0.003 -> dt 0.015
constexpr double kForwardWeight = 1.25;   // forward_reward_weight
constexpr double kHealthyReward = 5.0;    // healthy_reward, paid only while healthy
constexpr double kControlWeight = 0.1;    // ctrl_cost_weight
constexpr double kContactWeight = 5e-7;   // contact_cost_weight
constexpr double kContactCostMax = 10.0;  // contact_cost_range upper end
constexpr double kHealthyZMin = 1.0;      // healthy_z_range, torso qpos[2]
constexpr double kHealthyZMax = 2.0;
constexpr double kResetNoise = 0.01;  // qpos, qvel += U(-0.01, 0.01)
// Largest average backward speed (m/s) of the centre of mass over an episode that
// min_reward_per_step allows for: about twice the fastest backward centre-of-mass speed
// measured in any single step (1.34 m/s; episode means reached 0.57 m/s before the fall ends
// the episode), from a random search plus (1+1)-ES over open-loop sinusoid controllers
// (docs/ROBOTS.md), rounded up.
constexpr double kBackwardSpeedBound = 3.0;
// Bound on |action| used by the QD offset. The team policy scales its tanh outputs to each
// actuator's ctrlrange (+-0.4 here), so actions never exceed 0.4; the offset keeps the looser
// bound 1.0 (any action in [-1, 1] Robot::step accepts), which is valid, only not tight.
constexpr double kMaxAction = 1.0;

class Humanoid final : public Robot {
 public:
  explicit Humanoid(const RobotOptions& options) {
    load_model("humanoid.xml", options);
    name_ = "humanoid";
    frame_skip_ = kFrameSkip;
    term_names_ = {"forward", "healthy", "control", "contact"};
    reward_reads_contact_forces_ = true;

    const mjModel* m = model_.get();
    // v5 observation (348): qpos[2:], qvel, cinert[1:], cvel[1:], qfrc_actuator[6:],
    // cfrc_ext[1:] (world body rows and the free joint's actuator forces dropped), unclipped.
    full_view_.name = "humanoid";
    auto add_range = [this](ObsField field, int begin, int end) {
      for (int i = begin; i < end; ++i) full_view_.observation.push_back({field, i});
    };
    add_range(ObsField::kQpos, 2, m->nq);
    add_range(ObsField::kQvel, 0, m->nv);
    add_range(ObsField::kCinert, 10, 10 * m->nbody);
    add_range(ObsField::kCvel, 6, 6 * m->nbody);
    add_range(ObsField::kQfrcActuator, 6, m->nv);
    add_range(ObsField::kCfrcExt, 6, 6 * m->nbody);
    for (int i = 0; i < m->nu; ++i) full_view_.actuators.push_back(i);

    // MaMuJoCo "9|8": upper body (abdomen, arms) | legs.
    graph_.nodes = {"abdomen_y",       "abdomen_z",   "abdomen_x",      "right_hip_x",
                    "right_hip_z",     "right_hip_y", "right_knee",     "left_hip_x",
                    "left_hip_z",      "left_hip_y",  "left_knee",      "right_shoulder1",
                    "right_shoulder2", "right_elbow", "left_shoulder1", "left_shoulder2",
                    "left_elbow"};
    const std::vector<std::string> abdomen = {"abdomen_x", "abdomen_y", "abdomen_z"};
    const std::vector<std::string> right_hip = {"right_hip_x", "right_hip_y", "right_hip_z"};
    const std::vector<std::string> left_hip = {"left_hip_x", "left_hip_y", "left_hip_z"};
    auto join = [](std::vector<std::string> a, const std::vector<std::string>& b) {
      a.insert(a.end(), b.begin(), b.end());
      return a;
    };
    graph_.hyperedges = {
        abdomen,
        right_hip,
        left_hip,
        {"left_elbow", "left_shoulder1", "left_shoulder2"},
        {"right_elbow", "right_shoulder1", "right_shoulder2"},
        join({"left_knee"}, left_hip),
        join({"right_knee"}, right_hip),
        join({"left_shoulder1", "left_shoulder2"}, abdomen),
        join({"right_shoulder1", "right_shoulder2"}, abdomen),
        join(abdomen, left_hip),
        join(abdomen, right_hip),
    };
    graph_.partitions = {
        {"9|8",
         {{"abdomen_x", "abdomen_y", "abdomen_z", "right_shoulder1", "right_shoulder2",
           "right_elbow", "left_shoulder1", "left_shoulder2", "left_elbow"},
          {"left_hip_x", "left_hip_y", "left_hip_z", "right_hip_x", "right_hip_y", "right_hip_z",
           "right_knee", "left_knee"}}},
    };
    graph_.default_partition = "9|8";
    // MaMuJoCo v1 body lists: a node reads the bodies its joint moves and their neighbours.
    graph_.node_bodies = {
        {"abdomen_y", {"torso", "lwaist", "pelvis"}},
        {"abdomen_z", {"torso", "lwaist", "pelvis"}},
        {"abdomen_x", {"pelvis", "right_thigh", "left_thigh"}},
        {"right_hip_x", {"right_thigh", "right_shin"}},
        {"right_hip_z", {"right_thigh", "right_shin"}},
        {"right_hip_y", {"right_thigh", "right_shin"}},
        {"right_knee", {"right_shin", "right_foot"}},
        {"left_hip_x", {"left_thigh", "left_shin"}},
        {"left_hip_z", {"left_thigh", "left_shin"}},
        {"left_hip_y", {"left_thigh", "left_shin"}},
        {"left_knee", {"left_shin", "left_foot"}},
        {"right_shoulder1", {"torso", "right_upper_arm", "right_lower_arm"}},
        {"right_shoulder2", {"torso", "right_upper_arm", "right_lower_arm"}},
        {"right_elbow", {"right_lower_arm"}},
        {"left_shoulder1", {"torso", "left_upper_arm", "left_lower_arm"}},
        {"left_shoulder2", {"torso", "left_upper_arm", "left_lower_arm"}},
        {"left_elbow", {"left_lower_arm"}},
    };
    graph_.categories = {{ObsField::kQpos, ObsField::kQvel, ObsField::kCinert, ObsField::kCvel,
                          ObsField::kQfrcActuator, ObsField::kCfrcExt},
                         {ObsField::kQpos}};
    // Torso height and orientation quaternion qpos[2:7], free-joint velocities qvel[0:6].
    for (int i = 2; i < 7; ++i) graph_.globals.push_back({ObsField::kQpos, i});
    for (int i = 0; i < 6; ++i) graph_.globals.push_back({ObsField::kQvel, i});
    graph_.obsk = 1;

    set_feet({"right_foot", "left_foot"});
    set_leg({"left_hip_x", "left_hip_z", "left_hip_y", "left_knee"});

    // One step's reward is forward + healthy - control - contact with
    //   forward >= -1.25 * kBackwardSpeedBound on average over an episode (the forward terms
    //            of an episode telescope to its centre-of-mass displacement / dt),
    //   healthy >= 0 (the terminal step pays nothing),
    //   control <= 0.1 * nu * 1^2 = 1.7 for actions in [-1, 1] (the policy's actions lie in
    //            the ctrlrange +-0.4, so the real bound is 0.272; the loose one is kept),
    //   contact <= 10 (Gymnasium's clip),
    // so min_reward_per_step = -(3.75 + 1.7 + 10) = -15.45 and episode_length * 15.45 (4635
    // for 300 steps) keeps an episode's return non-negative.
    min_reward_per_step_ = -(kForwardWeight * backward_bound(kBackwardSpeedBound) +
                             kControlWeight * m->nu * kMaxAction * kMaxAction + kContactCostMax);
  }

 protected:
  void reset_state(mjData* d, Rng& rng) const override {
    mj_resetData(model_.get(), d);
    // Robot::reset adds cfrc_ext (the observation reads it).
    apply_reset_noise(model_.get(), d, rng, kResetNoise, kResetNoise, VelocityNoise::kUniform);
  }

  StepResult step_rules(mjData* d, const double* action, double* terms) const override {
    const mjModel* m = model_.get();
    // xipos is the kinematics of the last mj_forward / mj_step, as Gymnasium reads it.
    const double x_before = humanoid_mass_center_x(m, d);
    StepResult result = simulate(d, action);
    if (result.diverged) {
      std::fill(terms, terms + 4, 0.0);
      return result;
    }
    const double x_after = humanoid_mass_center_x(m, d);
    const double z = d->qpos[2];
    const bool healthy = z > kHealthyZMin && z < kHealthyZMax;

    double action_norm2 = 0.0;
    for (int i = 0; i < m->nu; ++i) action_norm2 += action[i] * action[i];
    double contact_norm2 = 0.0;
    for (int i = 0; i < 6 * m->nbody; ++i) contact_norm2 += d->cfrc_ext[i] * d->cfrc_ext[i];

    terms[0] = kForwardWeight * (x_after - x_before) / dt();
    terms[1] = healthy ? kHealthyReward : 0.0;
    terms[2] = -kControlWeight * action_norm2;
    terms[3] = -std::min(kContactWeight * contact_norm2, kContactCostMax);
    result.reward = terms[0] + terms[1] + terms[2] + terms[3];
    result.terminated = !healthy;
    return result;
  }
};

}  // namespace

double humanoid_mass_center_x(const mjModel* m, const mjData* d) {
  double mass = 0.0;
  double moment = 0.0;
  for (int b = 0; b < m->nbody; ++b) {
    mass += m->body_mass[b];
    moment += m->body_mass[b] * d->xipos[3 * b];
  }
  return moment / mass;
}

std::unique_ptr<Robot> make_humanoid(const RobotOptions& options) {
  return std::make_unique<Humanoid>(options);
}

}  // namespace mixme
