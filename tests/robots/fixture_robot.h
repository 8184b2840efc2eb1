#pragma once
// A tiny hand-written robot for the robots tests, so they run without the five real robots.
//
// Tree: world -> base (slide "root_z") -> head (ball "neck", no actuator)
//                                      -> upper (hinge "hip") -> lower ("knee") -> foot ("ankle")
//                                      -> tail (hinge "wag")
// qpos addresses: root_z 0, neck 1..4, hip 5, knee 6, ankle 7, wag 8; dof addresses: root_z 0,
// neck 1..3, hip 4, knee 5, ankle 6, wag 7. Actuators (ctrl order): m_knee, m_wag, m_ankle, m_hip.
// Graph edges hip-knee, knee-ankle, hip-wag; partitions "3" {knee,hip}|{ankle}|{wag},
// "missing" {hip}|{knee}, "twice" {hip,knee}|{knee,ankle,wag}; obsk 2.

#include <mujoco/mujoco.h>

#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>

#include "../support/unique_temp_dir.h"
#include "gtest/gtest.h"
#include "mixme/robots/robot.h"

namespace mixme::testing_fixture {

inline constexpr const char* kFixtureXml = R"(<mujoco model="fixture">
  <option timestep="0.005"/>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <body name="base" pos="0 0 0.3">
      <joint name="root_z" type="slide" axis="0 0 1"/>
      <geom name="base_geom" type="box" size="0.3 0.1 0.05" mass="2"/>
      <body name="head" pos="0.3 0 0.1">
        <joint name="neck" type="ball" damping="1"/>
        <geom type="sphere" size="0.05" mass="0.2" contype="0" conaffinity="0"/>
      </body>
      <body name="upper" pos="0 0 -0.05">
        <joint name="hip" type="hinge" axis="0 1 0" damping="1"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.1" size="0.02" mass="0.5"/>
        <body name="lower" pos="0 0 -0.1">
          <joint name="knee" type="hinge" axis="0 1 0" damping="1"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.08" size="0.02" mass="0.3"/>
          <body name="foot" pos="0 0 -0.1">
            <joint name="ankle" type="hinge" axis="0 1 0" damping="1"/>
            <geom name="foot_geom" type="sphere" size="0.03" mass="0.1"/>
          </body>
        </body>
      </body>
      <body name="tail" pos="-0.3 0 0">
        <joint name="wag" type="hinge" axis="0 0 1" damping="1"/>
        <geom type="capsule" fromto="0 0 0 -0.1 0 0" size="0.02" mass="0.2" contype="0" conaffinity="0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="m_knee" joint="knee" gear="2" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="m_wag" joint="wag" gear="3" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="m_ankle" joint="ankle" gear="4" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="m_hip" joint="hip" gear="5" ctrlrange="-1 1" ctrllimited="true"/>
  </actuator>
</mujoco>
)";

// Writes the fixture MJCF into a fresh folder of its own (mkdtemp, removed with the object)
// and points MIXME_MODELS there while alive: concurrent tests never share the file.
class ScopedModelsDir {
 public:
  ScopedModelsDir() : scratch_("fixture_models"), dir_(scratch_.str()) {
    std::ofstream(scratch_.file("mixme_fixture.xml")) << kFixtureXml;
    if (const char* old = std::getenv("MIXME_MODELS")) old_ = old;
    setenv("MIXME_MODELS", dir_.c_str(), 1);
  }
  ~ScopedModelsDir() {
    if (old_) {
      setenv("MIXME_MODELS", old_->c_str(), 1);
    } else {
      unsetenv("MIXME_MODELS");
    }
  }
  const std::string& dir() const { return dir_; }

 private:
  test_support::UniqueTempDir scratch_;
  std::string dir_;
  std::optional<std::string> old_;
};

class FixtureRobot : public Robot {
 public:
  explicit FixtureRobot(const RobotOptions& options = {}) {
    name_ = "fixture";
    {
      ScopedModelsDir models;
      load_model("mixme_fixture.xml", options);
    }
    frame_skip_ = 4;
    graph_.nodes = {"hip", "knee", "ankle", "wag"};
    graph_.hyperedges = {{"hip", "knee"}, {"knee", "ankle"}, {"hip", "wag"}};
    graph_.partitions = {{"3", {{"knee", "hip"}, {"ankle"}, {"wag"}}},
                         {"missing", {{"hip"}, {"knee"}}},
                         {"twice", {{"hip", "knee"}, {"knee", "ankle", "wag"}}}};
    graph_.default_partition = "3";
    graph_.obsk = 2;
    graph_.globals = {{ObsField::kQpos, 0}, {ObsField::kQvel, 0, 5.0}};
    full_view_.name = "fixture";
    for (int i = 0; i < model_->nq; ++i) full_view_.observation.push_back({ObsField::kQpos, i});
    for (int a = 0; a < model_->nu; ++a) full_view_.actuators.push_back(a);
    set_feet({"foot", "base"});
    set_leg({"m_knee", "m_ankle"});
  }
  JointGraph& mutable_graph() { return graph_; }
  using Robot::set_feet;
  using Robot::set_leg;

 protected:
  void reset_state(mjData* d, Rng&) const override {
    mj_resetData(model_.get(), d);
    mj_forward(model_.get(), d);
  }
  StepResult step_rules(mjData* d, const double* action, double*) const override {
    return simulate(d, action);
  }
};

}  // namespace mixme::testing_fixture
