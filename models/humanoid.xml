<!-- Mix-ME Humanoid: a 3D biped with 17 motors (Gymnasium v5 semantics).
     Free-floating torso; abdomen (z, y, x), two legs (hip x, z, y and knee), two arms
     (shoulder1, shoulder2, elbow). All geoms collide with each other and the floor
     (self-collision on, parent-child pairs filtered by MuJoCo). -->
<mujoco model="humanoid">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.003" integrator="RK4" solver="PGS" iterations="50"/>

  <default>
    <joint limited="true" armature="1" damping="1"/>
    <geom contype="1" conaffinity="1" condim="1" margin="0.001" density="1000" material="skin"/>
    <motor ctrllimited="true" ctrlrange="-0.4 0.4"/>
  </default>

  <visual>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.5 0.5 0.5"/>
    <map znear="0.02"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.45 0.6 0.8" rgb2="0.05 0.08 0.12"
             width="256" height="256"/>
    <texture name="ground" type="2d" builtin="checker" rgb1="0.22 0.3 0.36" rgb2="0.32 0.4 0.46"
             width="256" height="256" mark="edge" markrgb="0.6 0.65 0.7"/>
    <material name="ground" texture="ground" texrepeat="20 20" reflectance="0.15"/>
    <material name="skin" rgba="0.8 0.6 0.45 1" specular="0.3" shininess="0.4"/>
    <material name="torso" rgba="0.35 0.5 0.75 1" specular="0.3" shininess="0.4"/>
    <material name="right_limb" rgba="0.85 0.45 0.35 1" specular="0.3" shininess="0.4"/>
    <material name="left_limb" rgba="0.4 0.7 0.45 1" specular="0.3" shininess="0.4"/>
  </asset>

  <worldbody>
    <light name="sun" directional="true" pos="0 0 5" dir="0 0.2 -1" diffuse="0.8 0.8 0.8"
           specular="0.1 0.1 0.1" castshadow="true"/>
    <geom name="floor" type="plane" pos="0 0 0" size="30 30 0.125" condim="3"
          friction="1 0.1 0.1" material="ground"/>

    <body name="torso" pos="0 0 1.4">
      <camera name="track" mode="trackcom" pos="0 -4 0.5" xyaxes="1 0 0 0 0 1"/>
      <joint name="root" type="free" limited="false" armature="0" damping="0"/>
      <geom name="torso1" type="capsule" fromto="0 -0.07 0 0 0.07 0" size="0.07" material="torso"/>
      <geom name="head" type="sphere" pos="0 0 0.19" size="0.09"/>
      <geom name="uwaist" type="capsule" fromto="-0.01 -0.06 -0.12 -0.01 0.06 -0.12" size="0.06"
            material="torso"/>

      <body name="lwaist" pos="-0.01 0 -0.26" quat="1 0 -0.002 0">
        <geom name="lwaist" type="capsule" fromto="0 -0.06 0 0 0.06 0" size="0.06"
              material="torso"/>
        <joint name="abdomen_z" type="hinge" pos="0 0 0.065" axis="0 0 1" range="-45 45"
               stiffness="20" damping="5" armature="0.02"/>
        <joint name="abdomen_y" type="hinge" pos="0 0 0.065" axis="0 1 0" range="-75 30"
               stiffness="10" damping="5" armature="0.02"/>

        <body name="pelvis" pos="0 0 -0.165" quat="1 0 -0.002 0">
          <joint name="abdomen_x" type="hinge" pos="0 0 0.1" axis="1 0 0" range="-35 35"
                 stiffness="10" damping="5" armature="0.02"/>
          <geom name="butt" type="capsule" fromto="-0.02 -0.07 0 -0.02 0.07 0" size="0.09"
                material="torso"/>

          <body name="right_thigh" pos="0 -0.1 -0.04">
            <joint name="right_hip_x" type="hinge" axis="1 0 0" range="-25 5" stiffness="10"
                   damping="5" armature="0.01"/>
            <joint name="right_hip_z" type="hinge" axis="0 0 1" range="-60 35" stiffness="10"
                   damping="5" armature="0.01"/>
            <joint name="right_hip_y" type="hinge" axis="0 1 0" range="-110 20" stiffness="20"
                   damping="5" armature="0.008"/>
            <geom name="right_thigh" type="capsule" fromto="0 0 0 0 0.01 -0.34" size="0.06"
                  material="right_limb"/>
            <body name="right_shin" pos="0 0.01 -0.403">
              <joint name="right_knee" type="hinge" pos="0 0 0.02" axis="0 -1 0" range="-160 -2"
                     armature="0.006"/>
              <geom name="right_shin" type="capsule" fromto="0 0 0 0 0 -0.3" size="0.049"
                    material="right_limb"/>
              <body name="right_foot" pos="0 0 -0.45">
                <geom name="right_foot" type="sphere" pos="0 0 0.1" size="0.075"/>
              </body>
            </body>
          </body>

          <body name="left_thigh" pos="0 0.1 -0.04">
            <joint name="left_hip_x" type="hinge" axis="-1 0 0" range="-25 5" stiffness="10"
                   damping="5" armature="0.01"/>
            <joint name="left_hip_z" type="hinge" axis="0 0 -1" range="-60 35" stiffness="10"
                   damping="5" armature="0.01"/>
            <joint name="left_hip_y" type="hinge" axis="0 1 0" range="-110 20" stiffness="20"
                   damping="5" armature="0.01"/>
            <geom name="left_thigh" type="capsule" fromto="0 0 0 0 -0.01 -0.34" size="0.06"
                  material="left_limb"/>
            <body name="left_shin" pos="0 -0.01 -0.403">
              <joint name="left_knee" type="hinge" pos="0 0 0.02" axis="0 -1 0" range="-160 -2"
                     stiffness="1" armature="0.006"/>
              <geom name="left_shin" type="capsule" fromto="0 0 0 0 0 -0.3" size="0.049"
                    material="left_limb"/>
              <body name="left_foot" pos="0 0 -0.45">
                <geom name="left_foot" type="sphere" pos="0 0 0.1" size="0.075"/>
              </body>
            </body>
          </body>
        </body>
      </body>

      <body name="right_upper_arm" pos="0 -0.17 0.06">
        <joint name="right_shoulder1" type="hinge" axis="2 1 1" range="-85 60" stiffness="1"
               armature="0.0068"/>
        <joint name="right_shoulder2" type="hinge" axis="0 -1 1" range="-85 60" stiffness="1"
               armature="0.0051"/>
        <geom name="right_upper_arm" type="capsule" fromto="0 0 0 0.16 -0.16 -0.16" size="0.04"
              material="right_limb"/>
        <body name="right_lower_arm" pos="0.18 -0.18 -0.18">
          <joint name="right_elbow" type="hinge" axis="0 -1 1" range="-90 50" armature="0.0028"/>
          <geom name="right_lower_arm" type="capsule" fromto="0.01 0.01 0.01 0.17 0.17 0.17"
                size="0.031" material="right_limb"/>
          <geom name="right_hand" type="sphere" pos="0.18 0.18 0.18" size="0.04"/>
        </body>
      </body>

      <body name="left_upper_arm" pos="0 0.17 0.06">
        <joint name="left_shoulder1" type="hinge" axis="2 -1 1" range="-60 85" stiffness="1"
               armature="0.0068"/>
        <joint name="left_shoulder2" type="hinge" axis="0 1 1" range="-60 85" stiffness="1"
               armature="0.0051"/>
        <geom name="left_upper_arm" type="capsule" fromto="0 0 0 0.16 0.16 -0.16" size="0.04"
              material="left_limb"/>
        <body name="left_lower_arm" pos="0.18 0.18 -0.18">
          <joint name="left_elbow" type="hinge" axis="0 -1 -1" range="-90 50" armature="0.0028"/>
          <geom name="left_lower_arm" type="capsule" fromto="0.01 -0.01 0.01 0.17 -0.17 0.17"
                size="0.031" material="left_limb"/>
          <geom name="left_hand" type="sphere" pos="0.18 -0.18 0.18" size="0.04"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="abdomen_y" joint="abdomen_y" gear="100"/>
    <motor name="abdomen_z" joint="abdomen_z" gear="100"/>
    <motor name="abdomen_x" joint="abdomen_x" gear="100"/>
    <motor name="right_hip_x" joint="right_hip_x" gear="100"/>
    <motor name="right_hip_z" joint="right_hip_z" gear="100"/>
    <motor name="right_hip_y" joint="right_hip_y" gear="300"/>
    <motor name="right_knee" joint="right_knee" gear="200"/>
    <motor name="left_hip_x" joint="left_hip_x" gear="100"/>
    <motor name="left_hip_z" joint="left_hip_z" gear="100"/>
    <motor name="left_hip_y" joint="left_hip_y" gear="300"/>
    <motor name="left_knee" joint="left_knee" gear="200"/>
    <motor name="right_shoulder1" joint="right_shoulder1" gear="25"/>
    <motor name="right_shoulder2" joint="right_shoulder2" gear="25"/>
    <motor name="right_elbow" joint="right_elbow" gear="25"/>
    <motor name="left_shoulder1" joint="left_shoulder1" gear="25"/>
    <motor name="left_shoulder2" joint="left_shoulder2" gear="25"/>
    <motor name="left_elbow" joint="left_elbow" gear="25"/>
  </actuator>
</mujoco>
