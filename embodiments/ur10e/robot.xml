<!--
  rsim UR10e robot and shared world (include file; no free objects, no keyframe).

  A Universal Robots UR10e 6-DoF arm built from primitive geoms, with a flat pusher tool fixed on the flange
  (no gripper). Body offsets follow the MuJoCo Menagerie UR10e model (shared/reference/embodiments.md, section 5:
  shoulder z 0.181, upper_arm y 0.176, forearm (0, -0.137, 0.613), wrist_1 z 0.571, wrist_2 y 0.135, wrist_3 z 0.12),
  not the official DH table; the flange sits 0.117 m along wrist_3's +y (DH d6 0.11655, rounded). Joint limits,
  position-servo gains and force limits are Menagerie's; link shapes and the tool are rsim's own.

  Conventions
    - World: table top at z = 0, floor at z = -0.75. The arm base stands on the table at the origin; its yaw is
      chosen so that the workspace (and the arm at `home`) is in front of it, along world +x.
    - Collision bits (contype / conaffinity), as in rsim's other scenes:
        1 static world (table, floor)   : 1 / 14  (collides with objects, the tool, arm links)
        2 task objects (in task scenes) : 2 / 15  (collide with everything)
        4 pusher tool                   : 4 / 7   (world, objects)
        8 arm links                     : 8 / 3   (world, objects; never other arm links or the tool)
      The base does not collide (0 / 0).
    - Actuators: one position servo per joint, named as in Menagerie, all in group 1.
    - Cameras: `front` (fixed, across the table, looking back at the arm and the workspace) and `top` (fixed,
      straight down on the workspace: image right = world -y, image up = world +x).
-->
<mujoco model="rsim_ur10e_robot">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>

  <statistic center="0.6 0 0.3" extent="1.3"/>

  <default>
    <default class="ur">
      <joint type="hinge" axis="0 1 0" range="-6.28319 6.28319" armature="0.1"/>
      <geom contype="8" conaffinity="3" friction="1 0.005 0.0001" material="ur_grey"/>
      <!-- Menagerie's servos (general actuators with an affine bias, written here as position servos):
           force = kp (ctrl - q) - kv qdot, clamped to forcerange. -->
      <default class="ur/size4">
        <position kp="5000" kv="500" forcerange="-330 330" ctrlrange="-6.2831 6.2831"/>
      </default>
      <default class="ur/size3_limited">
        <joint range="-3.1415 3.1415"/>
        <position kp="5000" kv="500" forcerange="-150 150" ctrlrange="-3.1415 3.1415"/>
      </default>
      <default class="ur/size2">
        <position kp="5000" kv="500" forcerange="-56 56" ctrlrange="-6.2831 6.2831"/>
      </default>
      <default class="ur/cap">
        <geom material="ur_blue"/>
      </default>
      <default class="ur/base">
        <geom contype="0" conaffinity="0" material="ur_dark"/>
      </default>
      <default class="ur/tool">
        <geom contype="4" conaffinity="7" condim="3" friction="0.3 0.005 0.0001" material="tool"/>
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
    <material name="ur_grey" rgba="0.78 0.79 0.8 1" specular="0.4" shininess="0.3"/>
    <material name="ur_blue" rgba="0.45 0.65 0.8 1" specular="0.4" shininess="0.3"/>
    <material name="ur_dark" rgba="0.12 0.12 0.13 1" specular="0.3" shininess="0.2"/>
    <material name="tool" rgba="0.9 0.55 0.1 1" specular="0.2" shininess="0.2"/>
  </asset>

  <worldbody>
    <light name="key" pos="0.4 0.3 1.8" dir="0 -0.15 -1" directional="true" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1"/>
    <light name="fill" pos="1.5 0 1.2" dir="-0.7 0 -1" directional="true" diffuse="0.25 0.25 0.25" specular="0 0 0" castshadow="false"/>

    <geom name="floor" class="world" type="plane" pos="0 0 -0.75" size="3 3 0.05" material="floor"/>
    <body name="table" pos="0.55 0 0">
      <geom name="table" class="world" type="box" pos="0 0 -0.02" size="0.75 0.6 0.02" material="table"/>
      <geom name="table_leg_1" type="box" pos=" 0.69  0.54 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_2" type="box" pos="-0.69  0.54 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_3" type="box" pos=" 0.69 -0.54 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_4" type="box" pos="-0.69 -0.54 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
    </body>

    <!-- From (2.0, 0, 1.3), across the table, towards (0.4, 0, 0.3): image right = world +y. -->
    <camera name="front" pos="2.0 0 1.3" xyaxes="0 1 0 -0.53 0 0.848" fovy="60"/>
    <!-- Straight down from (0.65, 0, 1.6): image right = world -y, image up = world +x (away from the robot). -->
    <camera name="top" pos="0.65 0 1.6" xyaxes="0 -1 0 1 0 0" fovy="50"/>

    <!-- Base yaw +90 deg about z (as in Menagerie): the arm at `home` then reaches along world +x. -->
    <body name="base" pos="0 0 0" quat="0.7071068 0 0 0.7071068" childclass="ur">
      <geom name="base_plate" class="ur/base" type="cylinder" pos="0 0 0.01" size="0.1 0.01" mass="1.0"/>
      <geom name="base_drum" class="ur/base" type="cylinder" pos="0 0 0.06" size="0.09 0.05" mass="3.0"/>
      <body name="shoulder_link" pos="0 0 0.181">
        <joint name="shoulder_pan_joint" axis="0 0 1"/>
        <geom name="shoulder_drum" class="ur/cap" type="cylinder" fromto="0 0 -0.071 0 0 0.075" size="0.075" mass="4.6"/>
        <geom name="shoulder_hub" type="cylinder" fromto="0 0.0 0 0 0.11 0" size="0.072" mass="3.178"/>
        <body name="upper_arm_link" pos="0 0.176 0" quat="0.7071068 0 0.7071068 0">
          <joint name="shoulder_lift_joint"/>
          <geom name="shoulder_cap" class="ur/cap" type="cylinder" fromto="0 -0.07 0 0 0.08 0" size="0.078" mass="3.0"/>
          <geom name="upper_arm_tube" type="capsule" fromto="0 0 0.075 0 0 0.538" size="0.06" mass="7.13"/>
          <geom name="elbow_cap" class="ur/cap" type="cylinder" fromto="0 -0.075 0.613 0 0.065 0.613" size="0.068" mass="2.8"/>
          <body name="forearm_link" pos="0 -0.137 0.613">
            <joint name="elbow_joint" class="ur/size3_limited"/>
            <geom name="elbow_hub" type="cylinder" fromto="0 0.0 0 0 0.075 0" size="0.06" mass="0.9"/>
            <geom name="forearm_tube" type="capsule" fromto="0 0 0.06 0 0 0.52" size="0.046" mass="2.37"/>
            <geom name="wrist_1_cap" class="ur/cap" type="cylinder" fromto="0 -0.05 0.571 0 0.05 0.571" size="0.05" mass="0.6"/>
            <body name="wrist_1_link" pos="0 0 0.571" quat="0.7071068 0 0.7071068 0">
              <joint name="wrist_1_joint"/>
              <geom name="wrist_1_tube" type="cylinder" fromto="0 0.05 0 0 0.09 0" size="0.047" mass="0.96"/>
              <geom name="wrist_2_cap" class="ur/cap" type="cylinder" fromto="0 0.135 -0.05 0 0.135 0.05" size="0.05" mass="1.0"/>
              <body name="wrist_2_link" pos="0 0.135 0">
                <joint name="wrist_2_joint" axis="0 0 1"/>
                <geom name="wrist_2_tube" type="cylinder" fromto="0 0 0.05 0 0 0.07" size="0.047" mass="0.76"/>
                <geom name="wrist_3_cap" class="ur/cap" type="cylinder" fromto="0 -0.05 0.12 0 0.05 0.12" size="0.05" mass="1.2"/>
                <body name="wrist_3_link" pos="0 0 0.12">
                  <joint name="wrist_3_joint"/>
                  <geom name="flange" class="ur/base" type="cylinder" fromto="0 0.05 0 0 0.117 0" size="0.032" mass="0.202"/>
                  <!-- Tool flange: z axis = the tool axis (wrist_3 +y), 0.117 m from the wrist_3 axis. -->
                  <site name="attachment_site" pos="0 0.117 0" quat="0.7071068 -0.7071068 0 0" size="0.005" group="4"/>
                  <!-- Flat pusher, rigidly on the flange: a rod 0.12 m long and a paddle 8 cm wide (tool y) and 4 cm
                       tall (tool z), 1.2 cm thick along tool x, which is the push direction. `pusher` site: the
                       paddle's centre, 0.14 m from the flange. -->
                  <body name="pusher" pos="0 0.117 0" quat="0.7071068 -0.7071068 0 0">
                    <geom name="pusher_rod" class="ur/tool" type="cylinder" fromto="0 0 0 0 0 0.12" size="0.012" mass="0.12"/>
                    <geom name="pusher_paddle" class="ur/tool" type="box" pos="0 0 0.14" size="0.006 0.04 0.02" mass="0.08"/>
                    <site name="pusher" pos="0 0 0.14" size="0.006" rgba="1 0.2 0.2 0.6" group="4"/>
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
    <position name="shoulder_pan" class="ur/size4" joint="shoulder_pan_joint" group="1"/>
    <position name="shoulder_lift" class="ur/size4" joint="shoulder_lift_joint" group="1"/>
    <position name="elbow" class="ur/size3_limited" joint="elbow_joint" group="1"/>
    <position name="wrist_1" class="ur/size2" joint="wrist_1_joint" group="1"/>
    <position name="wrist_2" class="ur/size2" joint="wrist_2_joint" group="1"/>
    <position name="wrist_3" class="ur/size2" joint="wrist_3_joint" group="1"/>
  </actuator>
</mujoco>
