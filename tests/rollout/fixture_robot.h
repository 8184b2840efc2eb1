#pragma once
// A small planar two-legged robot for rollout tests, written to an MJCF file in a fresh folder:
// torso (slide x, slide z, hinge pitch) with a front and a back hip, each leg ending in a foot.
// Reward terms "forward" (x velocity) and "control" (-0.1 |a|^2); terminates when the torso
// drops below min_height. A huge gear makes saturated actions blow the simulation up.

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include "../support/unique_temp_dir.h"
#include "mixme/robots/reset_noise.h"
#include "mixme/robots/robot.h"

namespace mixme::testing {

struct FixtureOptions {
  double min_height = 0.0;  // terminate when torso z < min_height (0: never)
  double gear = 30.0;
};

class FixtureRobot final : public Robot {
 public:
  explicit FixtureRobot(FixtureOptions options = {}) : options_fixture_(options) {
    const std::string gear = std::to_string(options.gear);
    const std::string xml = R"(
<mujoco model="fixture">
  <option timestep="0.005"/>
  <default>
    <joint damping="0.5" limited="true"/>
    <geom contype="1" conaffinity="0" friction="0.8 0.1 0.1" density="500"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="50 50 0.1" conaffinity="1"/>
    <body name="torso" pos="0 0 0.45">
      <joint name="rootx" type="slide" axis="1 0 0" limited="false" damping="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" limited="false" damping="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" limited="false" damping="0"/>
      <geom type="capsule" fromto="-0.3 0 0 0.3 0 0" size="0.05"/>
      <body name="front" pos="0.3 0 0">
        <joint name="front_hip" type="hinge" axis="0 1 0" range="-60 60"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.35" size="0.04"/>
        <body name="front_foot" pos="0 0 -0.35"><geom type="sphere" size="0.05"/></body>
      </body>
      <body name="back" pos="-0.3 0 0">
        <joint name="back_hip" type="hinge" axis="0 1 0" range="-60 60"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.35" size="0.04"/>
        <body name="back_foot" pos="0 0 -0.35"><geom type="sphere" size="0.05"/></body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="front_hip" gear=")" +
                            gear + R"(" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="back_hip" gear=")" +
                            gear + R"(" ctrllimited="true" ctrlrange="-0.5 0.5"/>
  </actuator>
</mujoco>)";
    {
      // A folder of this robot's own: threads and processes never share the file. Loaded
      // through Robot::load_model (an absolute path), so MuJoCo's warnings go to the Robot
      // warning handler, not to a MUJOCO_LOG.TXT in the working folder.
      const test_support::UniqueTempDir scratch("rollout_fixture");
      const std::string path = scratch.file("fixture.xml");
      std::ofstream(path) << xml;
      load_model(path, {});
    }
    const mjModel* m = model_.get();
    name_ = "fixture";
    frame_skip_ = 4;
    term_names_ = {"forward", "control"};
    full_view_.name = "fixture";
    for (int i = 1; i < m->nq; ++i) full_view_.observation.push_back({ObsField::kQpos, i});
    for (int i = 0; i < m->nv; ++i) full_view_.observation.push_back({ObsField::kQvel, i, 10.0});
    full_view_.actuators = {0, 1};
    graph_.nodes = {"front_hip", "back_hip"};
    graph_.hyperedges = {{"front_hip", "back_hip"}};
    graph_.partitions = {{"2x1", {{"front_hip"}, {"back_hip"}}}};
    graph_.default_partition = "2x1";
    graph_.categories = {{ObsField::kQpos, ObsField::kQvel}, {ObsField::kQpos}};
    graph_.globals = {{ObsField::kQpos, 1}, {ObsField::kQpos, 2}, {ObsField::kQvel, 0}};
    graph_.obsk = 1;
    set_feet({"front_foot", "back_foot"});
    min_reward_per_step_ = -5.0;
  }

 protected:
  void reset_state(mjData* d, Rng& rng) const override {
    mj_resetData(model_.get(), d);
    apply_reset_noise(model_.get(), d, rng, 0.1, 0.1, VelocityNoise::kNormal);
  }

  StepResult step_rules(mjData* d, const double* action, double* terms) const override {
    const double x_before = d->qpos[0];
    StepResult result = simulate(d, action);
    if (result.diverged) {
      terms[0] = terms[1] = 0.0;
      return result;
    }
    terms[0] = (d->qpos[0] - x_before) / dt();
    terms[1] = -0.1 * (action[0] * action[0] + action[1] * action[1]);
    result.reward = terms[0] + terms[1];
    // qpos[1] is the slide offset from the initial torso height 0.45.
    result.terminated = 0.45 + d->qpos[1] < options_fixture_.min_height;
    return result;
  }

 private:
  FixtureOptions options_fixture_;
};

inline std::shared_ptr<const Robot> make_fixture(FixtureOptions options = {}) {
  return std::make_shared<FixtureRobot>(options);
}

}  // namespace mixme::testing
