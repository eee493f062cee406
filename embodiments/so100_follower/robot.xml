<!--
  rsim SO-ARM100 (LeRobot so100_follower) robot and shared world (include file; no free objects, no keyframe).

  A 5-DoF arm with a revolute jaw, built from primitive geoms. Body frames (offsets and orientations) follow the
  MuJoCo Menagerie SO-ARM100 model; joint limits, gains, armature and friction loss follow
  shared/reference/embodiments.md section 6. Joint and actuator names are LeRobot's motor names. Link shapes,
  the jaw geometry and the split of each link's mass over its geoms are rsim's own approximations.

  Conventions
    - World: table top at z = 0 (table centred at (0, -0.2)), floor at z = -0.75. The base sits at the origin and
      the arm reaches towards -y (at shoulder_pan = 0).
    - Fixed_Jaw frame: the jaw points along local -y, the moving jaw closes along local +x towards the fixed jaw
      (whose inner face is the plane x = 0.008); local z is normal to the jaw plane. At `home` the jaw points
      straight down with the fixed jaw on the world +x side.
    - gripper joint: positive opens. The inner faces are parallel at 0 with an 11 mm gap at the pads; the lower
      limit -0.174 closes the tips; 1.75 is wide open (about 9 cm at the tips).
    - Collision bits (contype / conaffinity), as in rsim's ALOHA:
        1 static world (table, floor)   : 1 / 14
        2 task objects (in task scenes) : 2 / 15
        4 jaws                          : 4 / 7
        8 arm links                     : 8 / 3
      The base does not collide (0 / 0). Parent/child contacts are filtered by MuJoCo, so the two jaws never
      touch each other.
    - Actuators: one <position> servo per joint, named like the joint, all in group 1, kp 50, dampratio 1
      (MuJoCo derives kv = 2 sqrt(kp I) from the joint's inertia at qpos0), forcerange +-3.5 N m,
      ctrlrange = joint range.
    - Physics: timestep 1/600 s, so 30 Hz control is exactly 20 physics steps.
    - Cameras: `top` (world, 0.6 m above (0, -0.22), straight down, image up = world -y so the base is at the
      bottom of the image) and `wrist` (on Fixed_Jaw, looking along the jaw at the grasp point); both fovy
      67.38 deg = 2 atan(128 / 192), i.e. fx = fy = 192 px at 256 x 256.
-->
<mujoco model="rsim_so100_follower_robot">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.0016666666666666668" integrator="implicitfast" cone="elliptic" impratio="10"
          noslip_iterations="3"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>

  <statistic center="0 -0.15 0.1" extent="0.5"/>

  <default>
    <default class="so100">
      <joint type="hinge" armature="0.1" frictionloss="0.1" damping="0"/>
      <geom type="box" contype="8" conaffinity="3" friction="1 0.005 0.0001" rgba="0.95 0.82 0.2 1"/>
      <position kp="50" dampratio="1" forcerange="-3.5 3.5" inheritrange="1"/>
      <default class="so100/print">
        <geom rgba="0.95 0.82 0.2 1"/>
      </default>
      <default class="so100/servo">
        <geom rgba="0.08 0.08 0.09 1"/>
      </default>
      <default class="so100/base">
        <geom contype="0" conaffinity="0" rgba="0.95 0.82 0.2 1"/>
      </default>
      <default class="so100/jaw">
        <geom contype="4" conaffinity="7" condim="4" friction="1.5 0.01 0.001" solref="0.004 1" solimp="0.95 0.99 0.001" rgba="0.92 0.78 0.18 1"/>
      </default>
      <default class="so100/pad">
        <geom contype="4" conaffinity="7" condim="4" friction="1.5 0.01 0.001" solref="0.004 1" solimp="0.95 0.99 0.001" rgba="0.15 0.15 0.16 1"/>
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
    <texture name="table" type="2d" builtin="checker" rgb1="0.62 0.55 0.45" rgb2="0.56 0.49 0.4" width="256" height="256"/>
    <material name="table" texture="table" texrepeat="8 8" specular="0.05" shininess="0.1"/>
    <material name="table_leg" rgba="0.35 0.33 0.3 1"/>
  </asset>

  <worldbody>
    <light name="key" pos="0.2 -0.4 1.5" dir="-0.1 0.2 -1" directional="true" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1"/>
    <light name="fill" pos="-0.6 0.4 1.0" dir="0.5 -0.5 -1" directional="true" diffuse="0.2 0.2 0.2" specular="0 0 0" castshadow="false"/>

    <geom name="floor" class="world" type="plane" pos="0 -0.2 -0.75" size="2 2 0.05" material="floor"/>
    <body name="table" pos="0 -0.2 0">
      <geom name="table" class="world" type="box" pos="0 0 -0.02" size="0.45 0.35 0.02" material="table"/>
      <geom name="table_leg_1" type="box" pos=" 0.4  0.3 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_2" type="box" pos="-0.4  0.3 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_3" type="box" pos=" 0.4 -0.3 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_4" type="box" pos="-0.4 -0.3 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
    </body>

    <!-- Straight down from (0, -0.22, 0.6): image right = world -x, image up = world -y (the base at the bottom). -->
    <camera name="top" pos="0 -0.22 0.6" xyaxes="-1 0 0 0 -1 0" fovy="67.38"/>

    <body name="Base" childclass="so100">
      <!-- Base plate and the shoulder_pan servo housing; mass from density (plays no part in the dynamics). -->
      <geom name="base_plate" class="so100/base" pos="0 -0.035 0.004" size="0.045 0.05 0.004"/>
      <geom name="base_housing" class="so100/base" pos="0 -0.045 0.0105" size="0.024 0.03 0.0065"/>
      <geom name="base_servo" class="so100/base" type="cylinder" pos="0 -0.0452 0.012" size="0.018 0.004" rgba="0.08 0.08 0.09 1"/>
      <!-- Frames below: local y is up at shoulder_pan's body, as in the Menagerie model. -->
      <body name="Rotation_Pitch" pos="0 -0.0452 0.0165" quat="0.707107 0.707107 0 0">
        <joint name="shoulder_pan" axis="0 1 0" range="-1.92 1.92"/>
        <geom name="pan_turntable" class="so100/print" type="cylinder" pos="0 0.004 0" euler="1.5708 0 0" size="0.022 0.004" mass="0.02"/>
        <geom name="shoulder_column" class="so100/print" pos="0 0.05 0.012" size="0.018 0.042 0.012" mass="0.04"/>
        <geom name="shoulder_servo" class="so100/servo" pos="0 0.1 0.03" size="0.0225 0.016 0.012" mass="0.059"/>
        <body name="Upper_Arm" pos="0 0.1025 0.0306" euler="1.5708 0 0">
          <joint name="shoulder_lift" axis="1 0 0" range="-3.32 0.174"/>
          <!-- Upper arm: from the shoulder axis to the elbow axis at (0, 0.11257, 0.028). -->
          <geom name="upper_arm_beam" class="so100/print" type="capsule" fromto="0 0.016 0.004 0 0.096 0.024" size="0.015" mass="0.10"/>
          <geom name="elbow_servo" class="so100/servo" pos="0 0.11257 0.028" size="0.0225 0.016 0.012" mass="0.062"/>
          <body name="Lower_Arm" pos="0 0.11257 0.028" euler="-1.5708 0 0">
            <joint name="elbow_flex" axis="1 0 0" range="-0.174 3.14"/>
            <!-- Forearm: from the elbow axis to the wrist axis at (0, 0.0052, 0.1349). -->
            <geom name="forearm_beam" class="so100/print" type="capsule" fromto="0 0.002 0.022 0 0.005 0.112" size="0.014" mass="0.09"/>
            <geom name="wrist_servo" class="so100/servo" pos="0 0.0052 0.1349" size="0.0225 0.012 0.016" mass="0.058"/>
            <body name="Wrist_Pitch_Roll" pos="0 0.0052 0.1349" euler="-1.5708 0 0">
              <joint name="wrist_flex" axis="1 0 0" range="-1.66 1.66"/>
              <geom name="wrist_bracket" class="so100/print" pos="0 -0.03 0" size="0.017 0.014 0.014" mass="0.02"/>
              <geom name="roll_servo" class="so100/servo" pos="0 -0.05 0" size="0.012 0.008 0.016" mass="0.046"/>
              <body name="Fixed_Jaw" pos="0 -0.0601 0" euler="0 1.5708 0">
                <joint name="wrist_roll" axis="0 1 0" range="-2.79 2.79"/>
                <!-- Jaw servo (the moving jaw pivots at (-0.0202, -0.0244)) and the fixed jaw's frame. -->
                <geom name="jaw_servo" class="so100/servo" pos="-0.008 -0.022 0" size="0.02 0.016 0.012" mass="0.05"/>
                <geom name="fixed_jaw_root" class="so100/jaw" pos="0.012 -0.045 0" size="0.006 0.012 0.011" mass="0.015"/>
                <geom name="fixed_jaw_finger" class="so100/jaw" pos="0.0115 -0.08 0" size="0.0035 0.023 0.01" mass="0.018"/>
                <geom name="fixed_jaw_pad" class="so100/pad" pos="0.0085 -0.085 0" size="0.0005 0.017 0.009" mass="0.002"/>
                <!-- Wrist camera housing and its bracket on the jaw servo, both behind the lens (visual only). -->
                <geom name="wrist_cam_bracket" class="so100/servo" pos="0 -0.03 0.022" size="0.006 0.003 0.01" contype="0" conaffinity="0" mass="0.002"/>
                <geom name="wrist_cam_body" class="so100/servo" pos="0 -0.03 0.04" size="0.012 0.004 0.008" contype="0" conaffinity="0" mass="0.006"/>
                <!-- Grasp point: 14.5 mm inboard of the fixed pad, 9 cm down the jaw (a 25 mm cube held here has 2 mm
                     of air to the fixed pad before the moving jaw pushes it over). -->
                <site name="gripper_site" pos="-0.006 -0.09 0" size="0.004" rgba="1 0.2 0.2 0.6" group="4"/>
                <!-- Wrist camera 3.5 cm above the jaw plane, in front of its housing, looking at the grasp point
                     (0, -0.09, 0): forward (0, -0.055, -0.035); image right = jaw +x (the fixed jaw on the right). -->
                <camera name="wrist" pos="0 -0.035 0.035" xyaxes="1 0 0 0 0.035 -0.055" fovy="67.38"/>
                <!-- Moving jaw: turned 180 deg about y, so its local x is the fixed jaw's -x; positive angle opens. -->
                <body name="Moving_Jaw" pos="-0.0202 -0.0244 0" quat="0 0 1 0">
                  <joint name="gripper" axis="0 0 1" range="-0.174 1.75"/>
                  <geom name="moving_jaw_hub" class="so100/jaw" type="cylinder" pos="0 0 0" size="0.008 0.012" mass="0.004"/>
                  <geom name="moving_jaw_arm" class="so100/jaw" pos="-0.0135 -0.02 0" size="0.0035 0.02 0.009" mass="0.006"/>
                  <geom name="moving_jaw_finger" class="so100/jaw" pos="-0.0135 -0.06 0" size="0.0035 0.02 0.009" mass="0.008"/>
                  <geom name="moving_jaw_pad" class="so100/pad" pos="-0.0165 -0.062 0" size="0.0005 0.016 0.008" mass="0.002"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="shoulder_pan" class="so100" joint="shoulder_pan" group="1"/>
    <position name="shoulder_lift" class="so100" joint="shoulder_lift" group="1"/>
    <position name="elbow_flex" class="so100" joint="elbow_flex" group="1"/>
    <position name="wrist_flex" class="so100" joint="wrist_flex" group="1"/>
    <position name="wrist_roll" class="so100" joint="wrist_roll" group="1"/>
    <position name="gripper" class="so100" joint="gripper" group="1"/>
  </actuator>
</mujoco>
