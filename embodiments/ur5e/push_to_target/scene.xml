<!--
  rsim UR5e push_to_target: the shared robot and world, one free block and a goal marker.
  Block: 0.05 m cube (half-size 0.025), 0.2 kg, resting on the table. Goal: a mocap body carrying a
  non-colliding green disc of radius 0.05 m (the success distance) on the table top.
  Task code randomises the block in x [0.40, 0.50], y [-0.15, 0.15] through `block_joint`, and the goal in
  x [0.60, 0.70], y [-0.15, 0.15] through the goal's mocap position (see task.yaml).
-->
<mujoco model="rsim_ur5e_push_to_target">
  <include file="../robot.xml"/>

  <worldbody>
    <body name="block" pos="0.45 0 0.025">
      <freejoint name="block_joint"/>
      <geom name="block" type="box" size="0.025 0.025 0.025" mass="0.2" rgba="0.85 0.1 0.1 1"
            contype="2" conaffinity="15" condim="3" friction="0.5 0.005 0.0001"/>
    </body>
    <body name="goal" mocap="true" pos="0.65 0 0">
      <geom name="goal" type="cylinder" pos="0 0 0.0005" size="0.05 0.0005" rgba="0.1 0.8 0.2 0.6"
            contype="0" conaffinity="0"/>
    </body>
  </worldbody>

  <keyframe>
    <!-- qpos: arm (6), block free joint (7). ctrl: arm (6). mpos: the goal. -->
    <key name="home"
         qpos="-1.5708 -1.5708 1.5708 -1.5708 -1.5708 0  0.45 0 0.025 1 0 0 0"
         ctrl="-1.5708 -1.5708 1.5708 -1.5708 -1.5708 0"
         mpos="0.65 0 0"/>
  </keyframe>
</mujoco>
