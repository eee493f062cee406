<!--
  rsim ALOHA robot and shared world (include file; no free objects, no keyframe).

  Two ViperX-300-s-class 6-DoF arms with a two-finger prismatic gripper each, built from primitive geoms.
  Joint offsets, axes and limits follow the ACT / gym-aloha kinematics (shared/reference/embodiments.md, section 1);
  link shapes and masses are rsim's own approximations.

  Conventions
    - World: table top at z = 0 (table centred at y = 0.6), floor at z = -0.75.
    - Left arm base at (-0.469, 0.5, 0) facing +x; right arm base at (0.469, 0.5, 0) turned 180 deg about z.
    - Joint qpos0 = 0 for the arm; the finger joints use `ref` so qpos0 is the ACT start opening (0.02239 m),
      which keeps a plain mj_resetData inside the finger limits.
    - Collision bits (contype / conaffinity):
        1 static world (table, floor)   : 1 / 14  (collides with objects, fingers, arm links)
        2 task objects (in task scenes) : 2 / 15  (collide with everything)
        4 fingers and pads              : 4 / 7   (world, objects, other fingers)
        8 arm links                     : 8 / 3   (world, objects; never other arm links or fingers)
      The bases rest on the table and do not collide at all (0 / 0).
    - Actuators: one position servo per arm joint (named like the joint) and one per gripper on the left finger;
      the right finger follows through a joint equality (q_right = -q_left). All actuators are in group 1.
      Order: left/waist .. left/wrist_rotate, left/gripper, right/waist .. right/wrist_rotate, right/gripper.
    - Cameras: `top` (fixed, straight down: image right = world +x, image up = world +y, so the left arm is on
      the image's left), `angle` (fixed, looking from (0, 0, 0.6) at (0, 0.5, 0)), `left_wrist` / `right_wrist`
      (rigidly mounted on each gripper_link, looking at the fingertips).
-->
<mujoco model="rsim_aloha_robot">
  <compiler angle="radian" autolimits="true"/>
  <!-- Grasp stability: elliptic friction cones, impratio 10 and 3 noslip iterations stop held objects from
       creeping out of the soft finger contacts. Measured with the right gripper holding the peg 3 cm off its
       centre: pyramidal / impratio 1 lets it pivot and slide by several mm/s; elliptic + impratio 10 still about
       1 deg/s; adding noslip brings it to zero. -->
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10" noslip_iterations="3"/>

  <visual>
    <global offwidth="1920" offheight="1080"/>
  </visual>

  <statistic center="0 0.5 0.1" extent="0.9"/>

  <default>
    <default class="vx">
      <joint type="hinge"/>
      <geom type="box" contype="8" conaffinity="3" friction="1 0.005 0.0001" rgba="0.13 0.13 0.14 1"/>
      <!-- Joint damping and armature: ACT's servos have no kv, so the damping here is what keeps them
           from ringing. Values are about 0.6-1x critical damping for the ACT kp and the arm's inertia at the
           start pose; armature stands in for the reflected rotor inertia of the geared servos. -->
      <default class="vx/waist">
        <joint axis="0 0 1" range="-3.14158 3.14158" damping="20" armature="0.05"/>
      </default>
      <default class="vx/shoulder">
        <joint axis="0 1 0" range="-1.85005 1.25664" damping="30" armature="0.1"/>
      </default>
      <default class="vx/elbow">
        <joint axis="0 1 0" range="-1.76278 1.6057" damping="15" armature="0.05"/>
      </default>
      <default class="vx/forearm_roll">
        <joint axis="1 0 0" range="-3.14158 3.14158" damping="0.3" armature="0.005"/>
      </default>
      <default class="vx/wrist_angle">
        <joint axis="0 1 0" range="-1.8675 2.23402" damping="0.8" armature="0.005"/>
      </default>
      <default class="vx/wrist_rotate">
        <joint axis="1 0 0" range="-3.14158 3.14158" damping="0.25" armature="0.002"/>
      </default>
      <default class="vx/base">
        <geom contype="0" conaffinity="0" rgba="0.1 0.1 0.11 1"/>
      </default>
      <default class="vx/link">
        <geom rgba="0.13 0.13 0.14 1"/>
      </default>
      <default class="vx/motor">
        <geom rgba="0.05 0.05 0.06 1"/>
      </default>
      <default class="vx/metal">
        <geom rgba="0.6 0.6 0.63 1"/>
      </default>
      <default class="vx/finger">
        <joint type="slide" axis="0 1 0" damping="3" armature="0.01" solreflimit="0.01 1"/>
        <geom type="box" contype="4" conaffinity="7" rgba="0.45 0.45 0.48 1"/>
      </default>
      <default class="vx/pad">
        <geom type="box" contype="4" conaffinity="7" condim="4" friction="1.5 0.01 0.001" rgba="0.85 0.45 0.1 1"/>
      </default>
    </default>
    <default class="world">
      <geom contype="1" conaffinity="14"/>
    </default>
  </default>

  <asset>
    <texture name="skybox" type="skybox" builtin="gradient" rgb1="0.55 0.65 0.75" rgb2="0.12 0.13 0.15" width="128" height="128"/>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.3 0.32 0.34" rgb2="0.24 0.26 0.28" width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="6 6" specular="0.1" shininess="0.1"/>
    <material name="table" rgba="0.58 0.5 0.4 1" specular="0.05" shininess="0.1"/>
    <material name="table_leg" rgba="0.35 0.33 0.3 1"/>
  </asset>

  <worldbody>
    <light name="key" pos="0 0.3 1.8" dir="0 0.15 -1" directional="true" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
    <light name="fill" pos="0 1.6 1.2" dir="0 -0.6 -1" directional="true" diffuse="0.2 0.2 0.2" specular="0 0 0" castshadow="false"/>

    <geom name="floor" class="world" type="plane" pos="0 0.6 -0.75" size="3 3 0.05" material="floor"/>
    <body name="table" pos="0 0.6 0">
      <geom name="table" class="world" type="box" pos="0 0 -0.02" size="0.8 0.5 0.02" material="table"/>
      <geom name="table_leg_1" type="box" pos=" 0.74  0.44 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_2" type="box" pos="-0.74  0.44 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_3" type="box" pos=" 0.74 -0.44 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_4" type="box" pos="-0.74 -0.44 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
    </body>

    <!-- Straight down from (0, 0.6, 0.8): camera x = world +x (image right), camera y = world +y (image up). -->
    <camera name="top" pos="0 0.6 0.8" xyaxes="1 0 0 0 1 0" fovy="78"/>
    <!-- From (0, 0, 0.6) towards the workspace centre (0, 0.5, 0): forward = (0, 0.5, -0.6), image right = +x. -->
    <camera name="angle" pos="0 0 0.6" xyaxes="1 0 0 0 0.6 0.5" fovy="78"/>

    <!-- ===================== left arm ===================== -->
    <body name="left/base_link" pos="-0.469 0.5 0">
      <geom name="left/base_plate" class="vx/base" type="box" pos="0 0 0.018" size="0.07 0.07 0.018"/>
      <geom name="left/base_drum" class="vx/base" type="cylinder" pos="0 0 0.054" size="0.045 0.018"/>
      <body name="left/shoulder_link" pos="0 0 0.079">
        <joint name="left/waist" class="vx/waist"/>
        <geom name="left/turntable" class="vx/link" type="cylinder" pos="0 0 0.008" size="0.046 0.008" mass="0.30"/>
        <geom name="left/shoulder_block" class="vx/motor" type="box" pos="0 0 0.034" size="0.026 0.04 0.022" mass="0.50"/>
        <body name="left/upper_arm_link" pos="0 0 0.04805">
          <joint name="left/shoulder" class="vx/shoulder"/>
          <geom name="left/shoulder_motor" class="vx/motor" type="cylinder" fromto="0 -0.036 0 0 0.036 0" size="0.03" mass="0.25"/>
          <geom name="left/upper_arm_beam" class="vx/link" type="capsule" fromto="0 0 0.035 0 0 0.255" size="0.024" mass="0.40"/>
          <geom name="left/upper_arm_knee" class="vx/link" type="capsule" fromto="0 0 0.255 0.05955 0 0.3" size="0.022" mass="0.15"/>
          <body name="left/upper_forearm_link" pos="0.05955 0 0.3">
            <joint name="left/elbow" class="vx/elbow"/>
            <geom name="left/elbow_motor" class="vx/motor" type="cylinder" fromto="0 -0.032 0 0 0.032 0" size="0.027" mass="0.12"/>
            <geom name="left/upper_forearm_beam" class="vx/link" type="box" pos="0.11 0 0" size="0.085 0.021 0.019" mass="0.23"/>
            <body name="left/lower_forearm_link" pos="0.2 0 0">
              <joint name="left/forearm_roll" class="vx/forearm_roll"/>
              <geom name="left/lower_forearm_tube" class="vx/link" type="capsule" fromto="0.01 0 0 0.07 0 0" size="0.02" mass="0.20"/>
              <geom name="left/wrist_motor" class="vx/motor" type="cylinder" fromto="0.1 -0.03 0 0.1 0.03 0" size="0.021" mass="0.20"/>
              <body name="left/wrist_link" pos="0.1 0 0">
                <joint name="left/wrist_angle" class="vx/wrist_angle"/>
                <geom name="left/wrist_block" class="vx/link" type="box" pos="0.04 0 0" size="0.022 0.018 0.018" mass="0.12"/>
                <body name="left/gripper_link" pos="0.069744 0 0">
                  <joint name="left/wrist_rotate" class="vx/wrist_rotate"/>
                  <geom name="left/gripper_housing" class="vx/motor" type="box" pos="0.028 0 0" size="0.026 0.03 0.024" mass="0.18"/>
                  <geom name="left/gripper_rail" class="vx/metal" type="box" pos="0.0687 0 0" size="0.007 0.064 0.01" mass="0.05"/>
                  <!-- Grasp point: midway between the finger pads, at the pads' centre along the gripper x axis. -->
                  <site name="left/gripper_site" pos="0.1047 0 0" size="0.006" rgba="1 0.2 0.2 0.6" group="4"/>
                  <!-- Wrist camera, fixed to the gripper: from (-0.1, 0, 0.16) towards (0.15, 0, 0) in gripper_link axes;
                       image right = gripper -y, image up = mostly gripper +z. fovy 20 frames the fingertips. -->
                  <camera name="left_wrist" pos="-0.1 0 0.16" xyaxes="0 -1 0 0.16 0 0.25" fovy="20"/>
                  <!-- Fingers slide along gripper y; the finger body sits at y = q (joint `ref` = start opening).
                       Each pad's inner face is 0.015 m inboard of q, so the pad gap is 2 (q - 0.015): 12 mm at the
                       closed limit (q = 0.021), 84 mm fully open (q = 0.057); a 4 cm cube is held at q ~ 0.034. -->
                  <body name="left/left_finger_link" pos="0.0687 0.02239 0">
                    <joint name="left/left_finger" class="vx/finger" range="0.021 0.057" ref="0.02239"/>
                    <geom name="left/left_finger_carriage" class="vx/finger" pos="0 0 0" size="0.01 0.006 0.018" mass="0.010"/>
                    <geom name="left/left_finger_blade" class="vx/finger" pos="0.029 -0.009 0" size="0.021 0.003 0.012" mass="0.006"/>
                    <geom name="left/left_finger_pad" class="vx/pad" pos="0.036 -0.0135 0" size="0.014 0.0015 0.012" mass="0.002"/>
                  </body>
                  <body name="left/right_finger_link" pos="0.0687 -0.02239 0">
                    <joint name="left/right_finger" class="vx/finger" range="-0.057 -0.021" ref="-0.02239"/>
                    <geom name="left/right_finger_carriage" class="vx/finger" pos="0 0 0" size="0.01 0.006 0.018" mass="0.010"/>
                    <geom name="left/right_finger_blade" class="vx/finger" pos="0.029 0.009 0" size="0.021 0.003 0.012" mass="0.006"/>
                    <geom name="left/right_finger_pad" class="vx/pad" pos="0.036 0.0135 0" size="0.014 0.0015 0.012" mass="0.002"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <!-- ===================== right arm ===================== -->
    <body name="right/base_link" pos="0.469 0.5 0" quat="0 0 0 1">
      <geom name="right/base_plate" class="vx/base" type="box" pos="0 0 0.018" size="0.07 0.07 0.018"/>
      <geom name="right/base_drum" class="vx/base" type="cylinder" pos="0 0 0.054" size="0.045 0.018"/>
      <body name="right/shoulder_link" pos="0 0 0.079">
        <joint name="right/waist" class="vx/waist"/>
        <geom name="right/turntable" class="vx/link" type="cylinder" pos="0 0 0.008" size="0.046 0.008" mass="0.30"/>
        <geom name="right/shoulder_block" class="vx/motor" type="box" pos="0 0 0.034" size="0.026 0.04 0.022" mass="0.50"/>
        <body name="right/upper_arm_link" pos="0 0 0.04805">
          <joint name="right/shoulder" class="vx/shoulder"/>
          <geom name="right/shoulder_motor" class="vx/motor" type="cylinder" fromto="0 -0.036 0 0 0.036 0" size="0.03" mass="0.25"/>
          <geom name="right/upper_arm_beam" class="vx/link" type="capsule" fromto="0 0 0.035 0 0 0.255" size="0.024" mass="0.40"/>
          <geom name="right/upper_arm_knee" class="vx/link" type="capsule" fromto="0 0 0.255 0.05955 0 0.3" size="0.022" mass="0.15"/>
          <body name="right/upper_forearm_link" pos="0.05955 0 0.3">
            <joint name="right/elbow" class="vx/elbow"/>
            <geom name="right/elbow_motor" class="vx/motor" type="cylinder" fromto="0 -0.032 0 0 0.032 0" size="0.027" mass="0.12"/>
            <geom name="right/upper_forearm_beam" class="vx/link" type="box" pos="0.11 0 0" size="0.085 0.021 0.019" mass="0.23"/>
            <body name="right/lower_forearm_link" pos="0.2 0 0">
              <joint name="right/forearm_roll" class="vx/forearm_roll"/>
              <geom name="right/lower_forearm_tube" class="vx/link" type="capsule" fromto="0.01 0 0 0.07 0 0" size="0.02" mass="0.20"/>
              <geom name="right/wrist_motor" class="vx/motor" type="cylinder" fromto="0.1 -0.03 0 0.1 0.03 0" size="0.021" mass="0.20"/>
              <body name="right/wrist_link" pos="0.1 0 0">
                <joint name="right/wrist_angle" class="vx/wrist_angle"/>
                <geom name="right/wrist_block" class="vx/link" type="box" pos="0.04 0 0" size="0.022 0.018 0.018" mass="0.12"/>
                <body name="right/gripper_link" pos="0.069744 0 0">
                  <joint name="right/wrist_rotate" class="vx/wrist_rotate"/>
                  <geom name="right/gripper_housing" class="vx/motor" type="box" pos="0.028 0 0" size="0.026 0.03 0.024" mass="0.18"/>
                  <geom name="right/gripper_rail" class="vx/metal" type="box" pos="0.0687 0 0" size="0.007 0.064 0.01" mass="0.05"/>
                  <!-- Grasp point: midway between the finger pads, at the pads' centre along the gripper x axis. -->
                  <site name="right/gripper_site" pos="0.1047 0 0" size="0.006" rgba="1 0.2 0.2 0.6" group="4"/>
                  <!-- Wrist camera, fixed to the gripper: from (-0.1, 0, 0.16) towards (0.15, 0, 0) in gripper_link axes;
                       image right = gripper -y, image up = mostly gripper +z. fovy 20 frames the fingertips. -->
                  <camera name="right_wrist" pos="-0.1 0 0.16" xyaxes="0 -1 0 0.16 0 0.25" fovy="20"/>
                  <!-- Fingers slide along gripper y; the finger body sits at y = q (joint `ref` = start opening).
                       Each pad's inner face is 0.015 m inboard of q, so the pad gap is 2 (q - 0.015): 12 mm at the
                       closed limit (q = 0.021), 84 mm fully open (q = 0.057); a 4 cm cube is held at q ~ 0.034. -->
                  <body name="right/left_finger_link" pos="0.0687 0.02239 0">
                    <joint name="right/left_finger" class="vx/finger" range="0.021 0.057" ref="0.02239"/>
                    <geom name="right/left_finger_carriage" class="vx/finger" pos="0 0 0" size="0.01 0.006 0.018" mass="0.010"/>
                    <geom name="right/left_finger_blade" class="vx/finger" pos="0.029 -0.009 0" size="0.021 0.003 0.012" mass="0.006"/>
                    <geom name="right/left_finger_pad" class="vx/pad" pos="0.036 -0.0135 0" size="0.014 0.0015 0.012" mass="0.002"/>
                  </body>
                  <body name="right/right_finger_link" pos="0.0687 -0.02239 0">
                    <joint name="right/right_finger" class="vx/finger" range="-0.057 -0.021" ref="-0.02239"/>
                    <geom name="right/right_finger_carriage" class="vx/finger" pos="0 0 0" size="0.01 0.006 0.018" mass="0.010"/>
                    <geom name="right/right_finger_blade" class="vx/finger" pos="0.029 0.009 0" size="0.021 0.003 0.012" mass="0.006"/>
                    <geom name="right/right_finger_pad" class="vx/pad" pos="0.036 0.0135 0" size="0.014 0.0015 0.012" mass="0.002"/>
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
    <!-- The right finger mirrors the left one: q(right_finger) = -q(left_finger). -->
    <joint name="left/finger_mirror" joint1="left/right_finger" joint2="left/left_finger" polycoef="0 -1 0 0 0" solref="0.005 1"/>
    <joint name="right/finger_mirror" joint1="right/right_finger" joint2="right/left_finger" polycoef="0 -1 0 0 0" solref="0.005 1"/>
  </equality>

  <actuator>
    <!-- left arm -->
    <position name="left/waist"        joint="left/waist"        group="1" kp="800"  ctrlrange="-3.14158 3.14158" forcerange="-150 150"/>
    <position name="left/shoulder"     joint="left/shoulder"     group="1" kp="1600" ctrlrange="-1.85005 1.25664" forcerange="-300 300"/>
    <position name="left/elbow"        joint="left/elbow"        group="1" kp="800"  ctrlrange="-1.76278 1.6057"  forcerange="-100 100"/>
    <position name="left/forearm_roll" joint="left/forearm_roll" group="1" kp="10"   ctrlrange="-3.14158 3.14158" forcerange="-100 100"/>
    <position name="left/wrist_angle"  joint="left/wrist_angle"  group="1" kp="50"   ctrlrange="-1.8675 2.23402"/>
    <position name="left/wrist_rotate" joint="left/wrist_rotate" group="1" kp="20"   ctrlrange="-3.14158 3.14158"/>
    <position name="left/gripper"      joint="left/left_finger"  group="1" kp="200"  ctrlrange="0.01844 0.058"/>
    <!-- right arm -->
    <position name="right/waist"        joint="right/waist"        group="1" kp="800"  ctrlrange="-3.14158 3.14158" forcerange="-150 150"/>
    <position name="right/shoulder"     joint="right/shoulder"     group="1" kp="1600" ctrlrange="-1.85005 1.25664" forcerange="-300 300"/>
    <position name="right/elbow"        joint="right/elbow"        group="1" kp="800"  ctrlrange="-1.76278 1.6057"  forcerange="-100 100"/>
    <position name="right/forearm_roll" joint="right/forearm_roll" group="1" kp="10"   ctrlrange="-3.14158 3.14158" forcerange="-100 100"/>
    <position name="right/wrist_angle"  joint="right/wrist_angle"  group="1" kp="50"   ctrlrange="-1.8675 2.23402"/>
    <position name="right/wrist_rotate" joint="right/wrist_rotate" group="1" kp="20"   ctrlrange="-3.14158 3.14158"/>
    <position name="right/gripper"      joint="right/left_finger"  group="1" kp="200"  ctrlrange="0.01844 0.058"/>
  </actuator>
</mujoco>
