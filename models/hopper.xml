<!-- Hopper: a planar one-legged robot (torso, thigh, leg, foot) moving in the x-z plane.
     Gymnasium v5 dynamics on MuJoCo 2.2.2. Bodies sit at their joint; heights in comments are
     world heights at qpos0. -->
<mujoco model="hopper">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option integrator="RK4" timestep="0.002"/>

  <default>
    <joint armature="1" damping="1" limited="true"/>
    <geom contype="1" conaffinity="1" condim="1" margin="0.001" solimp="0.8 0.8 0.01"
          solref="0.02 1" density="1000" material="body"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="200"/>
  </default>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.45 0.6 0.75" rgb2="0.05 0.08 0.12"
             width="512" height="512"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.22 0.3 0.36" rgb2="0.3 0.38 0.44"
             width="512" height="512" mark="edge" markrgb="0.55 0.6 0.65"/>
    <material name="floor" texture="grid" texrepeat="40 40" reflectance="0.15"/>
    <material name="body" rgba="0.75 0.55 0.4 1" specular="0.3" shininess="0.4"/>
    <material name="foot" rgba="0.5 0.35 0.25 1" specular="0.3" shininess="0.4"/>
  </asset>

  <worldbody>
    <light name="sun" directional="true" pos="0 0 5" dir="0 0 -1" diffuse="0.8 0.8 0.8"
           specular="0.2 0.2 0.2" castshadow="true"/>
    <!-- The floor takes the default class too (margin, solimp); condim 3, MuJoCo's friction. -->
    <geom name="floor" type="plane" pos="0 0 0" size="20 20 0.125" condim="3"
          friction="1 0.005 0.0001" material="floor"/>
    <!-- torso frame at the hip height 1.25; rootz has ref 1.25 so qpos[1] is that height. -->
    <body name="torso" pos="0 0 1.25">
      <camera name="track" mode="trackcom" pos="0 -3 -0.25" xyaxes="1 0 0 0 0 1"/>
      <joint name="rootx" type="slide" axis="1 0 0" armature="0" damping="0" limited="false"/>
      <joint name="rootz" type="slide" axis="0 0 1" ref="1.25" armature="0" damping="0"
             limited="false"/>
      <joint name="rooty" type="hinge" axis="0 1 0" armature="0" damping="0" limited="false"/>
      <!-- z 1.45 -> 1.05 -->
      <geom name="torso_geom" type="capsule" fromto="0 0 0.2 0 0 -0.2" size="0.05" friction="0.9"/>
      <!-- thigh joint at z 1.05 -->
      <body name="thigh" pos="0 0 -0.2">
        <joint name="thigh_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
        <!-- z 1.05 -> 0.6 -->
        <geom name="thigh_geom" type="capsule" fromto="0 0 0 0 0 -0.45" size="0.05" friction="0.9"/>
        <!-- leg joint at z 0.6 -->
        <body name="leg" pos="0 0 -0.45">
          <joint name="leg_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
          <!-- z 0.6 -> 0.1 -->
          <geom name="leg_geom" type="capsule" fromto="0 0 0 0 0 -0.5" size="0.04" friction="0.9"/>
          <!-- foot joint at z 0.1 -->
          <body name="foot" pos="0 0 -0.5">
            <joint name="foot_joint" type="hinge" axis="0 -1 0" range="-45 45"/>
            <geom name="foot_geom" type="capsule" fromto="-0.13 0 0 0.26 0 0" size="0.06"
                  friction="2.0" material="foot"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="thigh_joint" joint="thigh_joint"/>
    <motor name="leg_joint" joint="leg_joint"/>
    <motor name="foot_joint" joint="foot_joint"/>
  </actuator>
</mujoco>
