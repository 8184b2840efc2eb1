// A test-only robot, added by docs/EXTENDING.md's "Add a robot" steps alone (compiled only
// into mixme_extending_tests): a ball torso sliding in x, y and z on two hinged legs, one
// agent per leg. Its rules are those of HalfCheetah-v5 in miniature: reward = forward -
// control, no termination but divergence.

#include <memory>
#include <string>
#include <utility>

#include "mixme/robots/registry.h"
#include "mixme/robots/reset_noise.h"
#include "mixme/robots/robot.h"

namespace mixme {
namespace {

// Step 1, the model: generated text (load_model_xml); the torso is body 1. The two legs are
// mirror images: one leg's text (kLegXml, kHipMotorXml) is written out for each SIDE.
constexpr const char* kTinyXml = R"(<mujoco model="tiny">
  <option timestep="0.01"/>
  <worldbody>
    <geom name="floor" type="plane" size="20 20 0.1"/>
    <body name="torso" pos="0 0 0.25">
      <joint name="root_x" type="slide" axis="1 0 0"/>
      <joint name="root_y" type="slide" axis="0 1 0"/>
      <joint name="root_z" type="slide" axis="0 0 1"/>
      <geom name="torso_geom" type="sphere" size="0.08" mass="1"/>
LEGS    </body>
  </worldbody>
  <actuator>
MOTORS  </actuator>
</mujoco>
)";
// A leg at y = OFFSET from the torso, its hip hinge SIDE_hip and its foot body SIDE_foot.
constexpr const char* kLegXml = R"(      <body name="SIDE_leg" pos="0 OFFSET 0">
        <joint name="SIDE_hip" type="hinge" axis="0 1 0" range="-60 60" limited="true"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.15" size="0.02" mass="0.1"/>
        <body name="SIDE_foot" pos="0 0 -0.15">
          <geom type="sphere" size="0.03" mass="0.05"/>
        </body>
      </body>
)";
constexpr const char* kHipMotorXml =
    R"(    <motor name="SIDE_hip" joint="SIDE_hip" gear="2" ctrlrange="-1 1" ctrllimited="true"/>
)";

// text with every `from` replaced by `to`.
std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

std::string tiny_xml() {
  std::string legs, motors;
  for (const auto& [side, offset] : {std::pair{"left", "0.1"}, std::pair{"right", "-0.1"}}) {
    legs += replace_all(replace_all(kLegXml, "SIDE", side), "OFFSET", offset);
    motors += replace_all(kHipMotorXml, "SIDE", side);
  }
  return replace_all(replace_all(kTinyXml, "LEGS", legs), "MOTORS", motors);
}

constexpr double kControlWeight = 0.1;
constexpr double kResetNoise = 0.01;
// Largest average backward speed (m/s) over an episode the offset allows for; the legs'
// 2 N m motors move the 1.3 kg body far slower than this.
constexpr double kBackwardSpeedBound = 2.0;

class TinyRobot : public Robot {
 public:
  explicit TinyRobot(const RobotOptions& options) {
    // Step 2, the constructor.
    name_ = "tiny";
    load_model_xml(tiny_xml(), "tiny", options);
    frame_skip_ = 2;
    term_names_ = {"forward", "control"};
    const mjModel* m = model_.get();
    full_view_.name = "tiny";
    for (int i = 0; i < m->nq; ++i) full_view_.observation.push_back({ObsField::kQpos, i});
    for (int i = 0; i < m->nv; ++i) full_view_.observation.push_back({ObsField::kQvel, i});
    for (int a = 0; a < m->nu; ++a) full_view_.actuators.push_back(a);
    graph_.nodes = {"left_hip", "right_hip"};
    graph_.hyperedges = {{"left_hip", "right_hip"}};
    graph_.partitions = {{"2x1", {{"left_hip"}, {"right_hip"}}}};
    graph_.default_partition = "2x1";
    graph_.categories = {{ObsField::kQpos, ObsField::kQvel}, {ObsField::kQpos}};
    graph_.globals = {{ObsField::kQpos, 2}, {ObsField::kQvel, 0}, {ObsField::kQvel, 1}};
    set_feet({"left_foot", "right_foot"});
    set_leg({"left_hip"});
    // Step 3, the offset: forward >= -kBackwardSpeedBound on average over an episode (the
    // forward terms telescope to the x displacement / dt), control <= 0.1 * nu * 1^2.
    min_reward_per_step_ = -(backward_bound(kBackwardSpeedBound) + kControlWeight * m->nu);
  }

 protected:
  // Step 4, the rules.
  void reset_state(mjData* d, Rng& rng) const override {
    mj_resetData(model_.get(), d);
    apply_reset_noise(model_.get(), d, rng, kResetNoise, kResetNoise, VelocityNoise::kUniform);
  }

  StepResult step_rules(mjData* d, const double* action, double* terms) const override {
    const double x_before = d->qpos[0];
    StepResult r = simulate(d, action);
    if (r.diverged) {
      terms[0] = terms[1] = 0.0;
      return r;
    }
    double action_norm2 = 0.0;
    for (int i = 0; i < model_->nu; ++i) action_norm2 += action[i] * action[i];
    terms[0] = (d->qpos[0] - x_before) / dt();
    terms[1] = -kControlWeight * action_norm2;
    r.reward = terms[0] + terms[1];
    return r;
  }
};

std::unique_ptr<Robot> make_tiny(const RobotOptions& options) {
  return std::make_unique<TinyRobot>(options);
}

// Step 5, registered (in the library: one line in registry.cc's table).
const RobotRegistration kTiny({"tiny", make_tiny});

}  // namespace
}  // namespace mixme
