<!--
  rsim Google Robot (Everyday Robots / RT-1 class) and shared world (include file; no free objects, no keyframe).

  A 7-DoF arm with two revolute fingers on a mobile base, built from primitive geoms. Joint names, axes, body offsets,
  limits, position gains, force limits, joint damping / frictionloss / armature and gravity compensation follow the
  MuJoCo Menagerie `google_robot` model (shared/reference/embodiments.md, section 7); link shapes and the world are
  rsim's own. The base is FIXED: the wheels are drawn but not jointed, and there are no head pan / tilt joints
  (the head camera is rigidly mounted at SimplerEnv's pose with the head at pan 0).

  Conventions
    - World: floor at z = 0; base_link 0.06205 above it, at the origin, facing +x. A table in front of the robot
      has its top at z = 0.75 (its near edge at x = 0.35).
    - Joints, all hinges, axes in their body frames: joint_torso z, joint_shoulder y, joint_bicep z, joint_elbow y,
      joint_forearm z, joint_wrist y, joint_gripper z (wrist roll); joint_finger_right / joint_finger_left about their
      finger bodies' x. At q = 0 the arm points straight up.
    - Fingers: each finger body is splayed outward by 0.99 rad (as in Menagerie), so q = 0.01 is wide open, q = 0.99
      puts the fingers parallel and q = 1.3 closes them past parallel. One position servo drives the right finger;
      the left finger follows through a joint equality (q_left = q_right).
    - Collision bits (contype / conaffinity), as in rsim's other scenes:
        1 static world (table, floor)   : 1 / 14
        2 task objects (in task scenes) : 2 / 15
        4 fingers                       : 4 / 7   (world, objects, the other finger)
        8 arm links                     : 8 / 3   (world, objects; never other arm links or fingers)
      The base, column and head do not collide (0 / 0).
    - Actuators: `torso` .. `gripper_roll` (group 1, one per arm joint) and `gripper` (group 2, the right finger).
    - Camera `overhead_camera` on the head: SimplerEnv's pose (head pan axis 1.169 above link_base, tilt axis +0.0718 x,
      +0.11848 z, camera 0.10488 beyond it along the view), pitched down at the table; fovy 62.08 deg
      (640 x 512 with fx = fy = 425). `side` is a fixed world camera for thumbnails.
    - Sites: `tcp` 0.1635 beyond link_gripper along its z (SimplerEnv's TCP), between the fingertips.
-->
<mujoco model="rsim_google_robot">
  <compiler angle="radian" autolimits="true"/>
  <!-- 1/240 s: 80 physics steps make one 3 Hz control step exactly (Menagerie uses 0.004). -->
  <option timestep="0.004166666666666667" integrator="implicitfast" cone="elliptic" impratio="10"/>

  <visual>
    <global offwidth="1280" offheight="1024"/>
  </visual>

  <statistic center="0.4 0 0.8" extent="1.2"/>

  <default>
    <default class="gr">
      <joint type="hinge" damping="10" frictionloss="1" armature="0.1"/>
      <geom contype="8" conaffinity="3" friction="1 0.005 0.0001" material="gr_white"/>
      <default class="gr/body">
        <geom contype="0" conaffinity="0" material="gr_white"/>
      </default>
      <default class="gr/dark">
        <geom material="gr_dark"/>
      </default>
      <default class="gr/finger">
        <joint axis="1 0 0" range="0.01 1.3" damping="2" frictionloss="1" armature="0.1"/>
        <geom type="capsule" contype="4" conaffinity="7" condim="4" friction="1.2 0.01 0.001" material="gr_dark"/>
      </default>
    </default>
    <default class="world">
      <geom contype="1" conaffinity="14"/>
    </default>
  </default>

  <asset>
    <texture name="skybox" type="skybox" builtin="gradient" rgb1="0.55 0.65 0.75" rgb2="0.12 0.13 0.15" width="128" height="128"/>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.3 0.32 0.34" rgb2="0.24 0.26 0.28" width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="8 8" specular="0.1" shininess="0.1"/>
    <material name="table" rgba="0.58 0.5 0.4 1" specular="0.05" shininess="0.1"/>
    <material name="table_leg" rgba="0.35 0.33 0.3 1"/>
    <material name="gr_white" rgba="0.86 0.86 0.84 1" specular="0.3" shininess="0.3"/>
    <material name="gr_dark" rgba="0.15 0.15 0.16 1" specular="0.2" shininess="0.2"/>
    <material name="gr_glass" rgba="0.05 0.05 0.07 1" specular="0.6" shininess="0.8"/>
  </asset>

  <worldbody>
    <light name="key" pos="0.5 0.3 2.6" dir="0 -0.1 -1" directional="true" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1"/>
    <light name="fill" pos="2 1 2" dir="-0.7 -0.4 -1" directional="true" diffuse="0.25 0.25 0.25" specular="0 0 0" castshadow="false"/>

    <geom name="floor" class="world" type="plane" size="4 4 0.05" material="floor"/>
    <body name="table" pos="0.7 0 0.75">
      <geom name="table" class="world" type="box" pos="0 0 -0.02" size="0.35 0.6 0.02" material="table"/>
      <geom name="table_leg_1" type="box" pos=" 0.3  0.55 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_2" type="box" pos="-0.3  0.55 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_3" type="box" pos=" 0.3 -0.55 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
      <geom name="table_leg_4" type="box" pos="-0.3 -0.55 -0.385" size="0.025 0.025 0.365" material="table_leg" contype="0" conaffinity="0"/>
    </body>

    <!-- Fixed view from the robot's right front, looking at the arm and the table. -->
    <camera name="side" pos="1.3 -1.3 1.5" xyaxes="0.707 0.707 0 -0.35 0.35 0.87" fovy="50"/>

    <body name="base_link" pos="0 0 0.06205" childclass="gr">
      <!-- Mobile base (fixed here): drum, two drawn wheels, the column and the head. -->
      <geom name="base_drum" class="gr/body" type="cylinder" pos="0 0 0.08" size="0.22 0.1" mass="20"/>
      <geom name="wheel_left" class="gr/body" type="cylinder" pos="0 0.18283 0" quat="0.7071068 0.7071068 0 0" size="0.06435 0.0125" material="gr_dark" mass="1"/>
      <geom name="wheel_right" class="gr/body" type="cylinder" pos="0 -0.18283 0" quat="0.7071068 0.7071068 0 0" size="0.06435 0.0125" material="gr_dark" mass="1"/>
      <geom name="column" class="gr/body" type="box" pos="0 0 0.62" size="0.07 0.09 0.44" mass="8"/>
      <geom name="head_neck" class="gr/body" type="cylinder" pos="0 0 1.12" size="0.04 0.06" material="gr_dark" mass="0.5"/>
      <!-- Head at pan 0: the tilt axis 0.11848 above the pan axis and 0.0718 forward. -->
      <body name="head" pos="0.0718 0 1.28750">
        <geom name="head_shell" class="gr/body" type="box" pos="0.02 0 0" size="0.07 0.11 0.06" mass="1"/>
        <geom name="head_visor" class="gr/body" type="box" pos="0.088 0 0" size="0.004 0.09 0.035" material="gr_glass" mass="0.05"/>
        <!-- 0.10488 from the tilt axis along the view, pitched 50 deg below horizontal; image right = world -y. -->
        <camera name="overhead_camera" pos="0.0674 0 -0.0803" xyaxes="0 -1 0 0.766 0 0.643" fovy="62.08"/>
      </body>

      <body name="link_torso" pos="0 0 0.5945">
        <joint name="joint_torso" axis="0 0 1" range="-4.49 1.35"/>
        <geom name="torso_drum" type="cylinder" fromto="0 0 0 0 0 0.16" size="0.075" mass="1.9"/>
        <geom name="torso_mount" class="gr/dark" type="box" pos="0 -0.1 0.113" size="0.05 0.06 0.05" mass="0.569"/>
        <body name="link_shoulder" pos="0 -0.167289 0.113" gravcomp="1">
          <joint name="joint_shoulder" axis="0 1 0" range="-2.66 3.18"/>
          <geom name="shoulder_drum" class="gr/dark" type="cylinder" fromto="0 -0.06 0 0 0.05 0" size="0.06" mass="1.2"/>
          <geom name="shoulder_beam" type="capsule" fromto="0 0 0.06 0 0 0.2" size="0.055" mass="0.881"/>
          <body name="link_bicep" pos="0 0.002289 0.215029" gravcomp="1">
            <joint name="joint_bicep" axis="0 0 1" range="-2.13 3.71"/>
            <geom name="bicep_beam" type="capsule" fromto="0 0 0 0 -0.03 0.15" size="0.05" mass="1.0"/>
            <geom name="bicep_knee" class="gr/dark" type="cylinder" fromto="0 -0.02 0.185 0 -0.11 0.185" size="0.05" mass="0.399"/>
            <body name="link_elbow" pos="0 -0.064 0.185036" gravcomp="1">
              <joint name="joint_elbow" axis="0 1 0" range="-2.05 3.79"/>
              <geom name="elbow_beam" type="capsule" fromto="0 -0.05 0 0 -0.1 0.07" size="0.045" mass="0.789"/>
              <body name="link_forearm" pos="0 -0.101 0.0914359" gravcomp="1">
                <joint name="joint_forearm" axis="0 0 1" range="-2.92 2.92"/>
                <geom name="forearm_beam" type="capsule" fromto="0 0 0 0 0 0.22" size="0.045" mass="0.819"/>
                <body name="link_wrist" pos="0 -0.00604 0.2735" gravcomp="1">
                  <joint name="joint_wrist" axis="0 1 0" range="-1.79 1.79"/>
                  <geom name="wrist_drum" class="gr/dark" type="cylinder" fromto="0 -0.045 0 0 0.045 0" size="0.042" mass="0.3"/>
                  <geom name="wrist_beam" type="capsule" fromto="0 0 0.02 0 0 0.08" size="0.04" mass="0.244"/>
                  <body name="link_gripper" pos="0 0.0060384 0.10911" gravcomp="1">
                    <joint name="joint_gripper" axis="0 0 1" range="-4.49 1.35"/>
                    <geom name="palm" type="box" pos="0 0 0.035" size="0.035 0.05 0.025" mass="0.415"/>
                    <site name="tcp" pos="0 0 0.1635" size="0.006" rgba="1 0.2 0.2 0.6" group="4"/>
                    <!-- Right finger (at +y): splayed outward by 0.99 rad; positive q turns it inward. -->
                    <body name="link_finger_right" pos="0 0.025 0.05886" quat="0.879969 -0.475032 0 0" gravcomp="1">
                      <joint name="joint_finger_right" class="gr/finger"/>
                      <geom name="finger_right_base" class="gr/finger" fromto="0 0 0.008 0 0 0.064" size="0.011" mass="0.05"/>
                      <geom name="finger_right_tip" class="gr/finger" fromto="0 0 0.064 0 -0.009 0.108" size="0.009" mass="0.03"/>
                    </body>
                    <!-- Left finger (at -y): the right finger turned 180 deg about z, so the same shapes and joint. -->
                    <body name="link_finger_left" pos="0 -0.025 0.05886" quat="0 0 -0.475032 0.879969" gravcomp="1">
                      <joint name="joint_finger_left" class="gr/finger"/>
                      <geom name="finger_left_base" class="gr/finger" fromto="0 0 0.008 0 0 0.064" size="0.011" mass="0.05"/>
                      <geom name="finger_left_tip" class="gr/finger" fromto="0 0 0.064 0 -0.009 0.108" size="0.009" mass="0.03"/>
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

  <contact>
    <exclude body1="link_gripper" body2="link_finger_right"/>
    <exclude body1="link_gripper" body2="link_finger_left"/>
  </contact>

  <equality>
    <joint name="finger_mirror" joint1="joint_finger_left" joint2="joint_finger_right" polycoef="0 1 0 0 0" solref="0.005 1"/>
  </equality>

  <actuator>
    <position name="torso" joint="joint_torso" kp="40" ctrlrange="-4.49 1.35" forcerange="-150 150" group="1"/>
    <position name="shoulder" joint="joint_shoulder" kp="40" ctrlrange="-2.66 3.18" forcerange="-150 150" group="1"/>
    <position name="bicep" joint="joint_bicep" kp="40" ctrlrange="-2.13 3.71" forcerange="-30 30" group="1"/>
    <position name="elbow" joint="joint_elbow" kp="20" ctrlrange="-2.05 3.79" forcerange="-30 30" group="1"/>
    <position name="forearm" joint="joint_forearm" kp="20" ctrlrange="-2.92 2.92" forcerange="-30 30" group="1"/>
    <position name="wrist" joint="joint_wrist" kp="10" ctrlrange="-1.79 1.79" forcerange="-30 30" group="1"/>
    <position name="gripper_roll" joint="joint_gripper" kp="10" ctrlrange="-4.49 1.35" forcerange="-30 30" group="1"/>
    <position name="gripper" joint="joint_finger_right" kp="20" ctrlrange="0.01 1.3" forcerange="-30 30" group="2"/>
  </actuator>
</mujoco>
