<!--
  rsim Rethink Sawyer robot and shared tabletop world (include file; no free objects, no keyframe).

  A 7-DoF Sawyer arm built from primitive geoms. Body offsets follow the Rethink URDF
  (shared/reference/embodiments.md section 3); the frame rotations are the URDF's joint rpy, written as
  quaternions; every joint axis is its body's local z. Joint limits and the servo gains (kp / kv / forcerange
  per joint group) are the reference's (Menagerie). Link shapes, masses and the tool are rsim's own: the
  Sawyer in Menagerie has no gripper, and pushing needs none, so the flange carries a fixed (unactuated)
  hand with a rounded pusher finger.

  Conventions
    - World (Meta-World's layout): the robot base sits at the origin on a pedestal at table height and faces
      +y; the table top is at z = 0, centred at y = 0.6; floor at z = -0.75.
    - Collision bits (contype / conaffinity):
        1 static world (table, floor)   : 1 / 14
        2 task objects (in task scenes) : 2 / 15
        4 hand and pusher               : 4 / 3
        8 arm links                     : 8 / 3
      Arm links never collide with each other; the base and pedestal do not collide at all.
    - Gravity compensation (body gravcomp 1) on the moving links stands in for the Sawyer controller's own
      gravity compensation: with the reference's kp (800 / 500) and no compensation, the shoulder sags by
      about 0.07 rad under the arm's weight.
    - Actuators: one position servo per joint, a0 .. a6, all in group 1.
    - Sites: `tcp` at the pusher finger's lower end (the push point), `attachment_site` 0.0245 m beyond l6.
    - Cameras: `corner2` (fixed, the table's far right corner looking back at the robot and the workspace),
      `topview` (straight down over the workspace).
-->
<mujoco model="rsim_sawyer_robot">
  <compiler angle="radian" autolimits="true"/>
  <!-- Meta-World's 0.0025 s physics step; 5 substeps per 80 Hz control step (task.yaml). -->
  <option timestep="0.0025" integrator="implicitfast" cone="elliptic" impratio="10"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>

  <statistic center="0 0.5 0.3" extent="1.2"/>

  <default>
    <default class="sawyer">
      <joint type="hinge" axis="0 0 1" armature="0.1" damping="1"/>
      <geom contype="8" conaffinity="3" friction="1 0.005 0.0001" rgba="0.72 0.08 0.08 1"/>
      <default class="sawyer/dark">
        <geom rgba="0.15 0.15 0.16 1"/>
      </default>
      <default class="sawyer/tool">
        <geom contype="4" conaffinity="3" rgba="0.25 0.25 0.27 1"/>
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
    <texture name="table" type="2d" builtin="flat" rgb1="0.45 0.47 0.5" width="64" height="64"/>
    <material name="table" rgba="0.5 0.52 0.55 1" specular="0.05" shininess="0.1"/>
    <material name="table_leg" rgba="0.3 0.3 0.32 1"/>
  </asset>

  <worldbody>
    <light name="key" pos="0 0.4 2.0" dir="0 0.1 -1" directional="true" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1"/>
    <light name="fill" pos="1.2 1.5 1.2" dir="-0.6 -0.6 -1" directional="true" diffuse="0.25 0.25 0.25" specular="0 0 0" castshadow="false"/>

    <geom name="floor" class="world" type="plane" pos="0 0.5 -0.75" size="3 3 0.05" material="floor"/>
    <body name="table" pos="0 0.65 0">
      <geom name="table" class="world" type="box" pos="0 0 -0.02" size="0.6 0.5 0.02" material="table"/>
      <geom name="table_leg_1" type="box" pos=" 0.55  0.45 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_2" type="box" pos="-0.55  0.45 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_3" type="box" pos=" 0.55 -0.45 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_4" type="box" pos="-0.55 -0.45 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
    </body>
    <geom name="pedestal" type="cylinder" pos="0 0 -0.375" size="0.12 0.375" rgba="0.2 0.2 0.22 1" contype="0" conaffinity="0"/>

    <!-- From the table's far right corner (0.75, 1.35, 0.7) towards (0, 0.6, 0.05). -->
    <camera name="corner2" pos="0.75 1.35 0.7" xyaxes="-0.707 0.707 0 -0.367 -0.367 0.854" fovy="50"/>
    <!-- Straight down over the workspace: image right = world +x, image up = world +y. -->
    <camera name="topview" pos="0 0.75 1.2" xyaxes="1 0 0 0 1 0" fovy="50"/>

    <!-- ===================== arm ===================== -->
    <!-- The base is turned +90 deg about z, so the arm's zero pose points along world +y. -->
    <body name="base" quat="0.7071068 0 0 0.7071068">
      <geom name="base_drum" class="sawyer/dark" type="cylinder" pos="0 0 0.04" size="0.1 0.04" mass="2.0" contype="0" conaffinity="0"/>
      <body name="right_l0" pos="0 0 0.08" gravcomp="1">
        <joint name="right_j0" class="sawyer" range="-3.0503 3.0503"/>
        <geom name="l0_column" class="sawyer" type="cylinder" fromto="0 0 0 0 0 0.2" size="0.075" mass="3.8"/>
        <geom name="l0_shoulder" class="sawyer" type="cylinder" fromto="0.081 -0.02 0.237 0.081 0.1 0.237" size="0.07" mass="1.5"/>
        <body name="right_l1" pos="0.081 0.05 0.237" quat="0.5 -0.5 0.5 0.5" gravcomp="1">
          <joint name="right_j1" class="sawyer" range="-3.8095 2.2736"/>
          <geom name="l1_link" class="sawyer" type="capsule" fromto="0 0 0.03 0 -0.14 0.1425" size="0.065" mass="4.5"/>
          <body name="right_l2" pos="0 -0.14 0.1425" quat="0.7071068 0.7071068 0 0" gravcomp="1">
            <joint name="right_j2" class="sawyer" range="-3.0426 3.0426"/>
            <geom name="l2_link" class="sawyer" type="capsule" fromto="0 0 0 0 -0.042 0.26" size="0.055" mass="1.75"/>
            <body name="right_l3" pos="0 -0.042 0.26" quat="0.7071068 -0.7071068 0 0" gravcomp="1">
              <joint name="right_j3" class="sawyer" range="-3.0439 3.0439"/>
              <geom name="l3_link" class="sawyer/dark" type="capsule" fromto="0 0 0 0 -0.125 -0.1265" size="0.055" mass="2.5"/>
              <body name="right_l4" pos="0 -0.125 -0.1265" quat="0.7071068 0.7071068 0 0" gravcomp="1">
                <joint name="right_j4" class="sawyer" range="-2.9761 2.9761"/>
                <geom name="l4_link" class="sawyer" type="capsule" fromto="0 0 0 0 0.031 0.275" size="0.045" mass="1.1"/>
                <body name="right_l5" pos="0 0.031 0.275" quat="0.7071068 -0.7071068 0 0" gravcomp="1">
                  <joint name="right_j5" class="sawyer" range="-2.9761 2.9761"/>
                  <geom name="l5_link" class="sawyer/dark" type="capsule" fromto="0 0 0 0 -0.11 0.1053" size="0.04" mass="1.56"/>
                  <body name="right_l6" pos="0 -0.11 0.1053" quat="0.0616274 0.0616274 -0.7044161 0.7044161" gravcomp="1">
                    <joint name="right_j6" class="sawyer" range="-4.7124 4.7124"/>
                    <geom name="l6_flange" class="sawyer" type="cylinder" fromto="0 0 -0.015 0 0 0.0245" size="0.038" mass="0.33"/>
                    <site name="attachment_site" pos="0 0 0.0245" size="0.005" rgba="0.2 0.2 1 0.6" group="4"/>
                    <!-- Fixed hand: a housing and one rounded pusher finger along the tool axis (l6 z). -->
                    <body name="hand" pos="0 0 0.0245" quat="0.7071068 0 0 0.7071068" gravcomp="1">
                      <geom name="hand_housing" class="sawyer/tool" type="box" pos="0 0 0.025" size="0.03 0.045 0.025" mass="0.25"/>
                      <geom name="pusher" class="sawyer/tool" type="capsule" fromto="0 0 0.05 0 0 0.115" size="0.015" mass="0.05"
                            condim="3" friction="0.6 0.005 0.0001" rgba="0.85 0.85 0.87 1"/>
                      <site name="tcp" pos="0 0 0.115" size="0.006" rgba="1 0.2 0.2 0.6" group="4"/>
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

  <actuator>
    <!-- The reference's (Menagerie) gains per joint group; ctrlrange = joint range. -->
    <position name="a0" joint="right_j0" group="1" kp="800" kv="80" ctrlrange="-3.0503 3.0503" forcerange="-80 80"/>
    <position name="a1" joint="right_j1" group="1" kp="800" kv="80" ctrlrange="-3.8095 2.2736" forcerange="-80 80"/>
    <position name="a2" joint="right_j2" group="1" kp="800" kv="80" ctrlrange="-3.0426 3.0426" forcerange="-40 40"/>
    <position name="a3" joint="right_j3" group="1" kp="800" kv="80" ctrlrange="-3.0439 3.0439" forcerange="-40 40"/>
    <position name="a4" joint="right_j4" group="1" kp="500" kv="50" ctrlrange="-2.9761 2.9761" forcerange="-9 9"/>
    <position name="a5" joint="right_j5" group="1" kp="500" kv="50" ctrlrange="-2.9761 2.9761" forcerange="-9 9"/>
    <position name="a6" joint="right_j6" group="1" kp="500" kv="50" ctrlrange="-4.7124 4.7124" forcerange="-9 9"/>
  </actuator>
</mujoco>
