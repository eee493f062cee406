<!--
  rsim ALOHA TransferCube: the shared robot and world plus one free red cube.
  Cube: 0.04 m edge (half-size 0.02), 0.05 kg, resting on the table at its nominal position (0.1, 0.5).
  Task code randomises the cube in x in [0, 0.2], y in [0.4, 0.6] through the `cube_joint` free joint.
-->
<mujoco model="rsim_aloha_transfer_cube">
  <!-- MuJoCo resolves include paths against the directory of the top-level model file, which is this one. -->
  <include file="../robot.xml"/>

  <worldbody>
    <body name="cube" pos="0.1 0.5 0.02">
      <freejoint name="cube_joint"/>
      <geom name="cube" type="box" size="0.02 0.02 0.02" mass="0.05" rgba="0.85 0.1 0.1 1"
            contype="2" conaffinity="15" condim="4" friction="1 0.01 0.001"/>
    </body>
  </worldbody>

  <keyframe>
    <!-- qpos: left arm (6) + fingers (2), right arm (6) + fingers (2), cube free joint (7).
         ctrl: left arm (6), left gripper, right arm (6), right gripper. -->
    <key name="home"
         qpos="0 -0.96 1.16 0 -0.3 0 0.02239 -0.02239
               0 -0.96 1.16 0 -0.3 0 0.02239 -0.02239
               0.1 0.5 0.02 1 0 0 0"
         ctrl="0 -0.96 1.16 0 -0.3 0 0.02239
               0 -0.96 1.16 0 -0.3 0 0.02239"/>
  </keyframe>
</mujoco>
