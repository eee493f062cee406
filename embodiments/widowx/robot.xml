<!--
  rsim WidowX 250 s robot and shared world (include file; no free objects, no keyframe).

  A 6-DoF arm with a two-finger prismatic gripper, built from primitive geoms. Joint offsets, axes and limits, the
  finger travel, gains and the `home` pose follow the MuJoCo Menagerie trossen_wx250s model and the SimplerEnv URDF
  (shared/reference/embodiments.md section 8); link shapes are rsim's own approximations, with each link's mass
  taken from the Menagerie inertials.

  Conventions
    - World: table top at z = 0 (table centred at (0.3, 0)), floor at z = -0.75. The base sits at the origin and
      the arm faces +x at waist = 0 (as the Menagerie model).
    - Axes: waist z; shoulder, elbow, wrist_angle y; forearm_roll, wrist_rotate x; fingers slide along the gripper's y.
    - Finger joints carry `ref` = +-0.015 (the closed limit, as in the Menagerie `home`), so qpos0 is inside the
      finger limits; each finger body sits at y = q. The inner pad faces are 9 mm inboard of q: pad gap
      2 (q - 0.009), 12 mm closed (q = 0.015) to 56 mm open (q = 0.037).
    - Collision bits (contype / conaffinity), as in rsim's ALOHA:
        1 static world (table, floor)   : 1 / 14
        2 task objects (in task scenes) : 2 / 15
        4 fingers and pads              : 4 / 7
        8 arm links                     : 8 / 3
      The base does not collide (0 / 0).
    - Actuators: <position> servos named like the joints (waist .. wrist_rotate, group 1) and `gripper` on
      left_finger (group 2); right_finger follows through a joint equality (q_right = -q_left). kp 50 (gripper 200),
      dampratio 0.95 (kv from the joint inertia at qpos0), forcerange +-35, ctrlrange = joint range
      (Menagerie's `inheritrange`). Joints: armature 0.1, frictionloss 0.1 (Menagerie).
    - Physics: timestep 0.002 s (SimplerEnv's 500 Hz), so 5 Hz control is 100 physics steps.
    - Camera `third_view_camera` (SimplerEnv calls it `3rd_view_camera`; rsim names must start with a
      letter): fixed, at (0, -0.16, 0.36) beside and above the base, looking at (0.3, 0, 0);
      640 x 480 with fx = fy = 623.588 px, i.e. fovy = 2 atan(240 / 623.588) = 42.12 deg. Camera `overview`
      (rsim's own, for thumbnails and videos): from across the table, looking back at the robot.
-->
<mujoco model="rsim_widowx_robot">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10" noslip_iterations="3"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>

  <statistic center="0.25 0 0.15" extent="0.6"/>

  <default>
    <default class="wx">
      <joint type="hinge" axis="0 1 0" armature="0.1" frictionloss="0.1"/>
      <geom type="box" contype="8" conaffinity="3" friction="1 0.005 0.0001" rgba="0.12 0.12 0.13 1"/>
      <position kp="50" dampratio="0.95" forcerange="-35 35" inheritrange="1"/>
      <default class="wx/base">
        <geom contype="0" conaffinity="0" rgba="0.1 0.1 0.11 1"/>
      </default>
      <default class="wx/link">
        <geom rgba="0.12 0.12 0.13 1"/>
      </default>
      <default class="wx/motor">
        <geom rgba="0.05 0.05 0.06 1"/>
      </default>
      <default class="wx/metal">
        <geom rgba="0.6 0.6 0.63 1"/>
      </default>
      <default class="wx/finger">
        <joint type="slide" axis="0 1 0" solreflimit="0.01 1"/>
        <geom contype="4" conaffinity="7" rgba="0.45 0.45 0.48 1"/>
      </default>
      <default class="wx/pad">
        <geom contype="4" conaffinity="7" condim="4" friction="1.5 0.01 0.001" solref="0.01 1" rgba="0.2 0.55 0.85 1"/>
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
    <texture name="table" type="2d" builtin="checker" rgb1="0.6 0.6 0.62" rgb2="0.55 0.55 0.57" width="256" height="256"/>
    <material name="table" texture="table" texrepeat="8 8" specular="0.05" shininess="0.1"/>
    <material name="table_leg" rgba="0.35 0.33 0.3 1"/>
  </asset>

  <worldbody>
    <light name="key" pos="0.3 -0.3 1.5" dir="0 0.2 -1" directional="true" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1"/>
    <light name="fill" pos="1.0 0.5 1.0" dir="-0.6 -0.4 -1" directional="true" diffuse="0.2 0.2 0.2" specular="0 0 0" castshadow="false"/>

    <geom name="floor" class="world" type="plane" pos="0.3 0 -0.75" size="2 2 0.05" material="floor"/>
    <body name="table" pos="0.3 0 0">
      <geom name="table" class="world" type="box" pos="0 0 -0.02" size="0.4 0.4 0.02" material="table"/>
      <geom name="table_leg_1" type="box" pos=" 0.35  0.35 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_2" type="box" pos="-0.35  0.35 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_3" type="box" pos=" 0.35 -0.35 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_4" type="box" pos="-0.35 -0.35 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
    </body>

    <!-- From (0, -0.16, 0.36) towards (0.3, 0, 0): forward (0.3, 0.16, -0.36); image right = forward x world up. -->
    <camera name="third_view_camera" pos="0 -0.16 0.36" xyaxes="0.16 -0.3 0 0.108 0.0576 0.1156" fovy="42.12"/>
    <!-- rsim's overview (not a SimplerEnv camera): from across the table at (0.65, 0.14, 0.38) towards (0.15, 0, 0.14);
         image right = mostly world +y. -->
    <camera name="overview" pos="0.65 0.14 0.38" xyaxes="-0.14 0.5 0 -0.12 -0.0336 0.2696" fovy="55"/>

    <body name="wx250s/base_link" childclass="wx">
      <geom name="base_plate" class="wx/base" pos="-0.03 0 0.006" size="0.07 0.06 0.006"/>
      <geom name="base_drum" class="wx/base" type="cylinder" pos="0 0 0.04" size="0.045 0.028"/>
      <body name="wx250s/shoulder_link" pos="0 0 0.072">
        <joint name="waist" axis="0 0 1" range="-3.14158 3.14158"/>
        <geom name="turntable" class="wx/link" type="cylinder" pos="0 0 0.004" size="0.042 0.006" mass="0.20"/>
        <geom name="shoulder_block" class="wx/motor" pos="0 0 0.024" size="0.022 0.035 0.016" mass="0.281"/>
        <body name="wx250s/upper_arm_link" pos="0 0 0.03865">
          <joint name="shoulder" range="-1.88496 1.98968"/>
          <geom name="shoulder_motor" class="wx/motor" type="cylinder" fromto="0 -0.032 0 0 0.032 0" size="0.024" mass="0.12"/>
          <geom name="upper_arm_beam" class="wx/link" type="capsule" fromto="0 0 0.03 0 0 0.21" size="0.02" mass="0.23"/>
          <geom name="upper_arm_knee" class="wx/link" type="capsule" fromto="0 0 0.21 0.04975 0 0.25" size="0.018" mass="0.081"/>
          <body name="wx250s/upper_forearm_link" pos="0.04975 0 0.25">
            <joint name="elbow" range="-2.14675 1.6057"/>
            <geom name="elbow_motor" class="wx/motor" type="cylinder" fromto="0 -0.028 0 0 0.028 0" size="0.022" mass="0.08"/>
            <geom name="upper_forearm_beam" class="wx/link" pos="0.1 0 0" size="0.075 0.018 0.016" mass="0.155"/>
            <body name="wx250s/lower_forearm_link" pos="0.175 0 0">
              <joint name="forearm_roll" axis="1 0 0" range="-3.14158 3.14158"/>
              <geom name="lower_forearm_tube" class="wx/link" type="capsule" fromto="0.008 0 0 0.05 0 0" size="0.017" mass="0.12"/>
              <geom name="wrist_motor" class="wx/motor" type="cylinder" fromto="0.075 -0.025 0 0.075 0.025 0" size="0.018" mass="0.101"/>
              <body name="wx250s/wrist_link" pos="0.075 0 0">
                <joint name="wrist_angle" range="-1.74533 2.14675"/>
                <geom name="wrist_block" class="wx/link" pos="0.036 0 0" size="0.018 0.016 0.016" mass="0.085"/>
                <body name="wx250s/gripper_link" pos="0.065 0 0">
                  <joint name="wrist_rotate" axis="1 0 0" range="-3.14158 3.14158"/>
                  <geom name="gripper_housing" class="wx/motor" pos="0.022 0 0" size="0.02 0.026 0.02" mass="0.09"/>
                  <geom name="gripper_rail" class="wx/metal" pos="0.066 0 0" size="0.006 0.048 0.008" mass="0.02"/>
                  <!-- Grasp point: midway between the pads, at the pads' centre along the gripper's x. -->
                  <site name="gripper_site" pos="0.102 0 0" size="0.005" rgba="1 0.2 0.2 0.6" group="4"/>
                  <body name="wx250s/left_finger_link" pos="0.066 0.015 0">
                    <joint name="left_finger" class="wx/finger" range="0.015 0.037" ref="0.015"/>
                    <geom name="left_finger_carriage" class="wx/finger" pos="0 0 0" size="0.009 0.006 0.016" mass="0.008"/>
                    <geom name="left_finger_blade" class="wx/finger" pos="0.028 -0.0055 0" size="0.019 0.0025 0.011" mass="0.006"/>
                    <geom name="left_finger_pad" class="wx/pad" pos="0.036 -0.008 0" size="0.012 0.001 0.011" mass="0.002"/>
                  </body>
                  <body name="wx250s/right_finger_link" pos="0.066 -0.015 0">
                    <joint name="right_finger" class="wx/finger" range="-0.037 -0.015" ref="-0.015"/>
                    <geom name="right_finger_carriage" class="wx/finger" pos="0 0 0" size="0.009 0.006 0.016" mass="0.008"/>
                    <geom name="right_finger_blade" class="wx/finger" pos="0.028 0.0055 0" size="0.019 0.0025 0.011" mass="0.006"/>
                    <geom name="right_finger_pad" class="wx/pad" pos="0.036 0.008 0" size="0.012 0.001 0.011" mass="0.002"/>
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
    <joint name="finger_mirror" joint1="right_finger" joint2="left_finger" polycoef="0 -1 0 0 0" solref="0.005 1"/>
  </equality>

  <actuator>
    <position name="waist" class="wx" joint="waist" group="1"/>
    <position name="shoulder" class="wx" joint="shoulder" group="1"/>
    <position name="elbow" class="wx" joint="elbow" group="1"/>
    <position name="forearm_roll" class="wx" joint="forearm_roll" group="1"/>
    <position name="wrist_angle" class="wx" joint="wrist_angle" group="1"/>
    <position name="wrist_rotate" class="wx" joint="wrist_rotate" group="1"/>
    <position name="gripper" class="wx" joint="left_finger" group="2" kp="200"/>
  </actuator>
</mujoco>
