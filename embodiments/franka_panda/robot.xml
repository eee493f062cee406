<!--
  rsim Franka Emika Panda robot and shared tabletop world (include file; no free objects, no keyframe).

  A 7-DoF Panda arm with its two-finger parallel gripper, built from primitive geoms. Body offsets and frame
  rotations reproduce Franka's published modified-DH parameters (d1 0.333, d3 0.316, a4 0.0825, a5 -0.0825,
  d5 0.384, a7 0.088, flange 0.107; alpha 0, -pi/2, pi/2, pi/2, -pi/2, pi/2, pi/2), as in
  shared/reference/embodiments.md section 2. Joint limits, servo gains and force ranges are the reference's;
  link shapes and the collision set are rsim's own approximations. Masses follow Franka's published link masses.

  Conventions
    - World: the robot base (link0) stands on the table top at the origin; table top at z = 0, floor at z = -0.75.
      The arm faces +x; the workspace is in front of it (x 0.3 .. 0.75).
    - Collision bits (contype / conaffinity):
        1 static world (table, floor)   : 1 / 14
        2 task objects (in task scenes) : 2 / 15
        4 fingers and the hand          : 4 / 3
        8 arm links                     : 8 / 3
      Arm links and the hand never collide with each other, so no parent/child exclusions are needed.
    - Actuators: one position servo per arm joint (actuator1 .. actuator7, group 1, Menagerie's kp / kv /
      forcerange) and one gripper servo (`gripper`, group 2) on finger_joint1; finger_joint2 follows it through a
      joint equality. The gripper servo is the joint-space equivalent of Menagerie's tendon actuator: tendon
      0.5 (f1 + f2) with stiffness 100 N/m and damping 10 N s/m is, on the coupled finger coordinate, kp 100 and
      kv 10; ctrl is the finger opening in metres (0 closed, 0.04 open).
    - Sites: `grip_site` between the finger pads (the grasp point), `flange` at the hand mount.
    - Cameras: `agentview` (fixed, in front of the table looking back at the robot and the workspace),
      `eye_in_hand` (on the hand, looking along the gripper between the fingers).
-->
<mujoco model="rsim_franka_panda_robot">
  <compiler angle="radian" autolimits="true"/>
  <!-- 0.002 s physics, 25 substeps per 20 Hz control step (task.yaml). Elliptic cones and impratio 10 keep a
       held object from creeping out of the soft finger contacts. -->
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>

  <statistic center="0.4 0 0.3" extent="1.0"/>

  <default>
    <default class="panda">
      <!-- Armature stands in for the reflected rotor inertia; the servos' kv does most of the damping. -->
      <joint type="hinge" axis="0 0 1" armature="0.1" damping="1"/>
      <geom contype="8" conaffinity="3" friction="1 0.005 0.0001" rgba="0.95 0.95 0.95 1"/>
      <default class="panda/dark">
        <geom rgba="0.2 0.2 0.22 1"/>
      </default>
      <default class="panda/finger">
        <joint type="slide" axis="0 1 0" range="0 0.04" armature="0.01" damping="2" solreflimit="0.01 1"/>
        <geom type="box" contype="4" conaffinity="3" rgba="0.25 0.25 0.27 1"/>
      </default>
      <default class="panda/pad">
        <geom type="box" contype="4" conaffinity="3" condim="4" friction="1.5 0.01 0.001" rgba="0.1 0.1 0.1 1"/>
      </default>
    </default>
    <default class="world">
      <geom contype="1" conaffinity="14"/>
    </default>
  </default>

  <asset>
    <texture name="skybox" type="skybox" builtin="gradient" rgb1="0.6 0.68 0.78" rgb2="0.15 0.16 0.18" width="128" height="128"/>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.32 0.33 0.35" rgb2="0.26 0.27 0.29" width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="6 6" specular="0.1" shininess="0.1"/>
    <texture name="table" type="2d" builtin="flat" rgb1="0.62 0.52 0.40" rgb2="0.55 0.46 0.35" mark="random" random="0.05" markrgb="0.5 0.42 0.32" width="256" height="256"/>
    <material name="table" texture="table" texrepeat="3 3" specular="0.05" shininess="0.1"/>
    <material name="table_leg" rgba="0.35 0.33 0.3 1"/>
  </asset>

  <worldbody>
    <light name="key" pos="0.5 -0.3 2.0" dir="0 0.15 -1" directional="true" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1"/>
    <light name="fill" pos="1.5 0.5 1.2" dir="-0.8 -0.3 -1" directional="true" diffuse="0.25 0.25 0.25" specular="0 0 0" castshadow="false"/>

    <geom name="floor" class="world" type="plane" pos="0 0 -0.75" size="3 3 0.05" material="floor"/>
    <body name="table" pos="0.45 0 0">
      <geom name="table" class="world" type="box" pos="0 0 -0.02" size="0.6 0.6 0.02" material="table"/>
      <geom name="table_leg_1" type="box" pos=" 0.55  0.55 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_2" type="box" pos="-0.55  0.55 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_3" type="box" pos=" 0.55 -0.55 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_4" type="box" pos="-0.55 -0.55 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
    </body>

    <!-- Facing the robot from (1.35, 0, 1.0) towards (0.4, 0, 0.15): image right = world +y (the robot's left). -->
    <camera name="agentview" pos="1.35 0 1.0" xyaxes="0 1 0 -0.667 0 0.745" fovy="55"/>

    <!-- ===================== arm ===================== -->
    <body name="link0">
      <inertial pos="-0.04 0 0.06" mass="0.63" diaginertia="0.004 0.004 0.003"/>
      <geom name="link0_base" class="panda" type="cylinder" pos="0 0 0.03" size="0.09 0.03" contype="0" conaffinity="0"/>
      <geom name="link0_column" class="panda" type="cylinder" pos="0 0 0.1" size="0.065 0.05" contype="0" conaffinity="0"/>
      <body name="link1" pos="0 0 0.333">
        <joint name="joint1" class="panda" range="-2.8973 2.8973"/>
        <geom name="link1_column" class="panda" type="capsule" fromto="0 0 -0.18 0 0 -0.04" size="0.06" mass="3.5"/>
        <geom name="link1_shoulder" class="panda" type="cylinder" fromto="0 -0.065 0 0 0.065 0" size="0.06" mass="1.47"/>
        <body name="link2" quat="0.707107 -0.707107 0 0">
          <joint name="joint2" class="panda" range="-1.7628 1.7628"/>
          <geom name="link2_upper" class="panda" type="capsule" fromto="0 -0.04 0 0 -0.18 0" size="0.06" mass="0.646"/>
          <body name="link3" pos="0 -0.316 0" quat="0.707107 0.707107 0 0">
            <joint name="joint3" class="panda" range="-2.8973 2.8973"/>
            <geom name="link3_upper" class="panda" type="capsule" fromto="0 0 -0.14 0 0 -0.03" size="0.055" mass="2.0"/>
            <geom name="link3_elbow" class="panda" type="capsule" fromto="0.0 0 0 0.0825 0 0" size="0.055" mass="1.23"/>
            <body name="link4" pos="0.0825 0 0" quat="0.707107 0.707107 0 0">
              <joint name="joint4" class="panda" range="-3.0718 -0.0698"/>
              <geom name="link4_elbow" class="panda/dark" type="cylinder" fromto="0 0 -0.06 0 0 0.06" size="0.056" mass="2.0"/>
              <geom name="link4_lower" class="panda" type="capsule" fromto="0 0.02 0 -0.0825 0.11 0" size="0.055" mass="1.59"/>
              <body name="link5" pos="-0.0825 0.384 0" quat="0.707107 -0.707107 0 0">
                <joint name="joint5" class="panda" range="-2.8973 2.8973"/>
                <geom name="link5_forearm" class="panda" type="capsule" fromto="0 0 -0.27 0 0 -0.05" size="0.05" mass="1.0"/>
                <geom name="link5_wrist" class="panda" type="capsule" fromto="0 0.03 -0.04 0 0.03 0.0" size="0.045" mass="0.23"/>
                <body name="link6" quat="0.707107 0.707107 0 0">
                  <joint name="joint6" class="panda" range="-0.0175 3.7525"/>
                  <geom name="link6_joint" class="panda/dark" type="cylinder" fromto="0 0 -0.05 0 0 0.03" size="0.05" mass="1.1"/>
                  <geom name="link6_arm" class="panda" type="capsule" fromto="0.02 0 0 0.088 0 0" size="0.045" mass="0.57"/>
                  <body name="link7" pos="0.088 0 0" quat="0.707107 0.707107 0 0">
                    <joint name="joint7" class="panda" range="-2.8973 2.8973"/>
                    <geom name="link7_flange" class="panda/dark" type="cylinder" fromto="0 0 -0.04 0 0 0.1" size="0.045" mass="0.735"/>
                    <site name="flange" pos="0 0 0.107" size="0.005" rgba="0.2 0.2 1 0.6" group="4"/>
                    <!-- The hand is turned -45 deg about the flange axis, so its fingers close along the
                         hand's y axis. -->
                    <body name="hand" pos="0 0 0.107" quat="0.9238795 0 0 -0.3826834">
                      <geom name="hand_mount" class="panda/dark" type="cylinder" fromto="0 0 0 0 0 0.012" size="0.04" mass="0.1"
                            contype="4" conaffinity="3"/>
                      <geom name="hand_body" class="panda" type="box" pos="0 0 0.035" size="0.022 0.095 0.023" mass="0.63"
                            contype="4" conaffinity="3"/>
                      <!-- Grasp point: midway between the pads, at the pads' centre (0.0584 + 0.04 beyond the hand). -->
                      <site name="grip_site" pos="0 0 0.0984" size="0.006" rgba="1 0.2 0.2 0.6" group="4"/>
                      <!-- Eye-in-hand camera: beside the hand body, looking along the hand's +z (camera -z) and
                           slightly in towards the fingers; image right = hand +y. -->
                      <camera name="eye_in_hand" pos="0.07 0 0.03" xyaxes="0 1 0 0.96 0 0.28" fovy="75"/>
                      <!-- Fingers slide along hand y; the finger body sits at y = q (0 closed, 0.04 open) and each
                           pad's inner face lies on y = q, so the pad gap is 2 q: 8 cm open, a 5 cm cube held at
                           q ~ 0.025. -->
                      <body name="left_finger" pos="0 0 0.0584">
                        <joint name="finger_joint1" class="panda/finger"/>
                        <geom name="left_finger_link" class="panda/finger" pos="0 0.009 0.0135" size="0.01 0.007 0.0135" mass="0.010"/>
                        <geom name="left_finger_pad" class="panda/pad" pos="0 0.004 0.04" size="0.009 0.004 0.0135" mass="0.005"/>
                      </body>
                      <body name="right_finger" pos="0 0 0.0584" quat="0 0 0 1">
                        <joint name="finger_joint2" class="panda/finger"/>
                        <geom name="right_finger_link" class="panda/finger" pos="0 0.009 0.0135" size="0.01 0.007 0.0135" mass="0.010"/>
                        <geom name="right_finger_pad" class="panda/pad" pos="0 0.004 0.04" size="0.009 0.004 0.0135" mass="0.005"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <equality>
    <!-- The second finger mirrors the first: q(finger_joint2) = q(finger_joint1). -->
    <joint name="finger_mirror" joint1="finger_joint2" joint2="finger_joint1" polycoef="0 1 0 0 0" solref="0.005 1"/>
  </equality>

  <actuator>
    <!-- Arm: Menagerie's gains (kp, kv, forcerange) per joint group; ctrlrange = joint range. -->
    <position name="actuator1" joint="joint1" group="1" kp="4500" kv="450" ctrlrange="-2.8973 2.8973" forcerange="-87 87"/>
    <position name="actuator2" joint="joint2" group="1" kp="4500" kv="450" ctrlrange="-1.7628 1.7628" forcerange="-87 87"/>
    <position name="actuator3" joint="joint3" group="1" kp="3500" kv="350" ctrlrange="-2.8973 2.8973" forcerange="-87 87"/>
    <position name="actuator4" joint="joint4" group="1" kp="3500" kv="350" ctrlrange="-3.0718 -0.0698" forcerange="-87 87"/>
    <position name="actuator5" joint="joint5" group="1" kp="2000" kv="200" ctrlrange="-2.8973 2.8973" forcerange="-12 12"/>
    <position name="actuator6" joint="joint6" group="1" kp="2000" kv="200" ctrlrange="-0.0175 3.7525" forcerange="-12 12"/>
    <position name="actuator7" joint="joint7" group="1" kp="2000" kv="200" ctrlrange="-2.8973 2.8973" forcerange="-12 12"/>
    <!-- Gripper: finger opening in metres; the joint-space form of Menagerie's tendon servo (see the header). -->
    <position name="gripper" joint="finger_joint1" group="2" kp="100" kv="10" ctrlrange="0 0.04" forcerange="-100 100"/>
  </actuator>
</mujoco>
