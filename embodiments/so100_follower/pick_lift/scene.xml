<!--
  rsim SO-100 pick_lift: the shared robot and world plus one free red cube.
  Cube: 0.025 m edge (half-size 0.0125), 0.02 kg, resting on the table at its nominal position (0, -0.2).
  Task code randomises the cube in x in [-0.08, 0.08], y in [-0.25, -0.16] and yaw in [-0.6, 0.6] rad through
  the `cube_joint` free joint.
-->
<mujoco model="rsim_so100_follower_pick_lift">
  <include file="../robot.xml"/>

  <worldbody>
    <body name="cube" pos="0 -0.2 0.0125">
      <freejoint name="cube_joint"/>
      <geom name="cube" type="box" size="0.0125 0.0125 0.0125" mass="0.02" rgba="0.85 0.1 0.1 1"
            contype="2" conaffinity="15" condim="4" friction="1 0.01 0.001"/>
    </body>
  </worldbody>

  <keyframe>
    <!-- qpos: shoulder_pan, shoulder_lift, elbow_flex, wrist_flex, wrist_roll, gripper, then the cube free joint (7).
         The arm pose is the Menagerie `home` (jaw pointing down above the table); the jaw is closed to 0. -->
    <key name="home"
         qpos="0 -1.57 1.57 1.57 -1.57 0
               0 -0.2 0.0125 1 0 0 0"
         ctrl="0 -1.57 1.57 1.57 -1.57 0"/>
  </keyframe>
</mujoco>
