<!--
  rsim Google Robot pick_can (SimplerEnv "pick coke can"): the shared robot and world plus one free can.
  Can: a coke-can-sized cylinder, radius 0.033 m, height 0.122 m (half-height 0.061), 0.35 kg, standing upright on
  the table (top at z = 0.75), nominally at (0.57, -0.08). Task code randomises it in x [0.50, 0.65],
  y [-0.20, 0.05] through `can_joint`.
-->
<mujoco model="rsim_google_robot_pick_can">
  <include file="../robot.xml"/>

  <worldbody>
    <body name="can" pos="0.57 -0.08 0.811">
      <freejoint name="can_joint"/>
      <geom name="can" type="cylinder" size="0.033 0.061" mass="0.35" rgba="0.75 0.05 0.08 1"
            contype="2" conaffinity="15" condim="4" friction="1 0.01 0.001"/>
      <geom name="can_lid" type="cylinder" pos="0 0 0.0605" size="0.027 0.0008" rgba="0.75 0.75 0.78 1"
            contype="0" conaffinity="0" mass="0.001"/>
    </body>
  </worldbody>

  <keyframe>
    <!-- qpos: torso, shoulder, bicep, elbow, forearm, wrist, gripper roll, right finger, left finger (9), can (7).
         ctrl: the 7 arm joints, then the finger servo (0.01 = open). -->
    <key name="home"
         qpos="-0.4 0.2 0 1.4 0 1.5 0 0.01 0.01  0.57 -0.08 0.811 1 0 0 0"
         ctrl="-0.4 0.2 0 1.4 0 1.5 0 0.01"/>
  </keyframe>
</mujoco>
