#include "mixme/robots/many_segment_mjcf.h"

#include <fmt/format.h>

#include <stdexcept>
#include <string>

namespace mixme {
namespace {

// Textures, materials and the light: only the renderer reads them.
constexpr const char* kVisualAssets = R"(  <asset>
    <texture builtin="gradient" height="100" rgb1="1 1 1" rgb2="0 0 0" type="skybox" width="100"/>
    <texture builtin="flat" height="1278" mark="cross" markrgb="1 1 1" name="texgeom" random="0.01" rgb1="0.8 0.6 0.4" rgb2="0.8 0.6 0.4" type="cube" width="127"/>
    <texture builtin="checker" height="100" name="texplane" rgb1="0 0 0" rgb2="0.8 0.8 0.8" type="2d" width="100"/>
    <material name="MatPlane" reflectance="0.5" shininess="1" specular="1" texrepeat="{}" texture="texplane"/>
    <material name="geom" texture="texgeom" texuniform="true"/>
  </asset>
)";
constexpr const char* kLight =
    R"(    <light cutoff="100" diffuse="1 1 1" dir="-0 0 -1.3" directional="true" exponent="1" pos="0 0 1.3" specular=".1 .1 .1"/>
)";

// The document both generated models share: `model` names it, `prelude` holds its compiler,
// option and default elements, `floor_and_torso` the floor geom and the torso's opening lines
// (its body closes after the chain), `chain` the segments and `motors` the actuator lines;
// texrepeat is the floor texture's repeat.
std::string mjcf_document(const std::string& model, const char* prelude, const char* texrepeat,
                          const char* floor_and_torso, const std::string& chain,
                          const std::string& motors) {
  return fmt::format(R"(<mujoco model="{}">
{}{}  <worldbody>
{}{}{}    </body>
  </worldbody>
  <actuator>
{}  </actuator>
</mujoco>
)",
                     model, prelude, fmt::format(fmt::runtime(kVisualAssets), texrepeat), kLight,
                     floor_and_torso, chain, motors);
}

// One swimmer link: a unit capsule hanging back from its joint.
std::string swimmer_link(const std::string& body, int joint, int axis_z) {
  return fmt::format(
      R"(<body name="{}" pos="{}">
<geom density="1000" fromto="0 0 0 -1 0 0" size="0.1" type="capsule"/>
<joint axis="0 0 {}" limited="true" name="rot{}" pos="0 0 0" range="-100 100" type="hinge"/>
)",
      body, joint == 0 ? "0.5 0 0" : "-1 0 0", axis_z, joint);
}

}  // namespace

std::string many_segment_swimmer_mjcf(int segments) {
  if (segments < 2) throw std::invalid_argument("many_segment_swimmer_mjcf: segments < 2");
  std::string chain;
  // mid0 .. mid<n-2>, then "back" with the last joint. MaMuJoCo alternates the joint axis of
  // the inner links (mid<i>, 1 <= i <= n-2: +z for odd i, -z for even i).
  for (int i = 0; i < segments - 1; ++i) {
    chain += swimmer_link("mid" + std::to_string(i), i, i == 0 || i % 2 == 1 ? 1 : -1);
  }
  chain += swimmer_link("back", segments - 1, 1) + "</body>\n";
  for (int i = 0; i < segments - 1; ++i) chain += "</body>\n";
  std::string motors;
  for (int i = 0; i < segments; ++i) {
    motors += fmt::format(
        R"(    <motor ctrllimited="true" ctrlrange="-1 1" gear="150.0" joint="rot{0}" name="rot{0}"/>
)",
        i);
  }
  return mjcf_document(
      "manyagent_swimmer_" + std::to_string(segments),
      R"(  <compiler angle="degree" inertiafromgeom="true"/>
  <option density="4000" integrator="RK4" timestep="0.01" viscosity="0.1"/>
  <default>
    <geom conaffinity="0" condim="1" contype="0" material="geom" rgba="0.8 0.6 .4 1"/>
    <joint armature="0.1"/>
  </default>
)",
      "30 30",
      R"(    <geom condim="3" material="MatPlane" name="floor" pos="0 0 -0.1" rgba="0.8 0.9 0.8 1" size="40 40 0.1" type="plane"/>
    <body name="torso" pos="0 0 0">
      <camera name="track" mode="trackcom" pos="0 -3 3" xyaxes="1 0 0 0 1 1"/>
      <geom density="1000" fromto="1.5 0 0 0.5 0 0" size="0.1" type="capsule"/>
      <joint axis="1 0 0" name="slider1" pos="0 0 0" type="slide"/>
      <joint axis="0 1 0" name="slider2" pos="0 0 0" type="slide"/>
      <joint axis="0 0 1" name="rot" pos="0 0 0" type="hinge"/>
)",
      chain, motors);
}

namespace {

// One leg: an aux capsule from the torso to the hip along (ax, ay), the thigh (hip joint,
// about z) along (dx, dy) and the lower leg (ankle joint) along 2 (dx, dy).
std::string ant_leg(const std::string& leg_body, const std::string& aux_body,
                    const std::string& aux_geom, const std::string& thigh_geom,
                    const std::string& foot_geom, int leg, int segment, double ax, double ay,
                    double dx, double dy, const char* ankle_axis, const char* ankle_range) {
  return fmt::format(
      R"(<body name="{0}" pos="0 0 0">
  <geom fromto="0.0 0.0 0.0 {13} {14} 0.0" name="{2}" size="0.08" type="capsule"/>
  <body name="{1}" pos="{13} {14} 0">
    <joint axis="0 0 1" name="hip{9}_{10}" pos="0.0 0.0 0.0" range="-30 30" type="hinge"/>
    <geom fromto="0.0 0.0 0.0 {5} {6} 0.0" name="{3}" size="0.08" type="capsule"/>
    <body name="foot{9}_{10}" pos="{5} {6} 0">
      <joint axis="{7}" name="ankle{9}_{10}" pos="0.0 0.0 0.0" range="{8}" type="hinge"/>
      <geom fromto="0.0 0.0 0.0 {11} {12} 0.0" name="{4}" size="0.08" type="capsule"/>
    </body>
  </body>
</body>
)",
      leg_body, aux_body, aux_geom, thigh_geom, foot_geom, dx, dy, ankle_axis, ankle_range, leg,
      segment, 2 * dx, 2 * dy, ax, ay);
}

}  // namespace

std::string many_segment_ant_mjcf(int segments) {
  if (segments < 1) throw std::invalid_argument("many_segment_ant_mjcf: segments < 1");
  // Segment 0: legs forward-left and back-right (ankles 30..70 deg); segment s >= 1: a torso
  // link 1 m behind the previous one, legs out sideways then backward (-70..-30 deg).
  std::string chain = ant_leg("front_left_leg_0", "aux1_0", "aux1_geom_0", "left_leg_geom_0",
                              "left_ankle_geom_0", 1, 0, 0.2, 0.2, 0.2, 0.2, "-1 1 0", "30 70") +
                      ant_leg("right_back_leg_0", "aux2_0", "aux2_geom_0", "rightback_leg_geom_0",
                              "second_ankle_geom_0", 2, 0, 0.2, -0.2, 0.2, -0.2, "1 1 0", "30 70");
  for (int s = 1; s < segments; ++s) {
    const std::string n = std::to_string(s);
    chain += fmt::format(R"(<body name="torso_{}" pos="-1 0 0">
<geom density="100" fromto="1 0 0 0 0 0" size="0.1" type="capsule"/>
)",
                         s);
    chain += ant_leg("front_right_leg_" + n, "aux_2_" + n, "aux1_geom_" + n, "right_leg_geom_" + n,
                     "right_ankle_geom_" + n, 1, s, 0.0, 0.2, -0.2, 0.2, "1 1 0", "-70 -30");
    chain += ant_leg("back_leg_" + n, "aux2_" + n, "aux2_geom_" + n, "back_leg_geom_" + n,
                     "third_ankle_geom_" + n, 2, s, 0.0, -0.2, -0.2, -0.2, "-1 1 0", "-70 -30");
  }
  for (int s = 1; s < segments; ++s) chain += "</body>\n";
  std::string motors;
  for (int s = 0; s < segments; ++s) {
    for (const char* joint : {"hip1", "ankle1", "hip2", "ankle2"}) {
      motors += fmt::format(
          R"(    <motor ctrllimited="true" ctrlrange="-1.0 1.0" gear="150" joint="{0}_{1}" name="{0}_{1}"/>
)",
          joint, s);
    }
  }
  return mjcf_document(
      "manyagent_ant_" + std::to_string(segments),
      R"(  <compiler angle="degree" inertiafromgeom="true"/>
  <option integrator="RK4" timestep="0.01"/>
  <default>
    <joint armature="1" damping="1" limited="true"/>
    <geom conaffinity="0" condim="3" density="5.0" friction="1 0.5 0.5" margin="0.01" rgba="0.8 0.6 0.4 1"/>
  </default>
)",
      "60 60",
      R"(    <geom conaffinity="1" condim="3" material="MatPlane" name="floor" pos="0 0 0" rgba="0.8 0.9 0.8 1" size="40 40 40" type="plane"/>
    <body name="torso_0" pos="0 0 0.75">
      <camera name="track" mode="trackcom" pos="0 -3 0.3" xyaxes="1 0 0 0 0 1"/>
      <joint armature="0" damping="0" limited="false" margin="0.01" name="root" pos="0 0 0" type="free"/>
)",
      chain, motors);
}

}  // namespace mixme
