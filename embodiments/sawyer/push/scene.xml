<!--
  rsim Sawyer push (Meta-World push-v3-like): the shared Sawyer and table plus a free puck and a goal marker.
  Puck: a cylinder of radius 0.025 m and height 0.04 m, 0.1 kg, red.
  Goal: a green disc of radius 0.05 m (the success radius) drawn on the table; a mocap body with a visual-only
        geom, so the task's reset can move it and the reward can read it from the state.
  Task code draws the puck's (x, y) and the goal's (x, y) from the seed.
-->
<mujoco model="rsim_sawyer_push">
  <!-- MuJoCo resolves include paths against the directory of the top-level model file, which is this one. -->
  <include file="../robot.xml"/>

  <worldbody>
    <body name="puck" pos="0 0.65 0.02">
      <freejoint name="puck_joint"/>
      <geom name="puck" type="cylinder" size="0.025 0.02" mass="0.1" rgba="0.85 0.12 0.1 1"
            contype="2" conaffinity="15" condim="3" friction="0.6 0.005 0.0001"/>
    </body>
    <body name="goal" mocap="true" pos="0.05 0.85 0">
      <geom name="goal_marker" type="cylinder" size="0.05 0.0005" pos="0 0 0.0005" rgba="0.1 0.75 0.2 0.8"
            contype="0" conaffinity="0"/>
    </body>
  </worldbody>

  <keyframe>
    <!-- qpos: arm (7), puck free joint (7). ctrl: arm (7). mpos: goal marker. -->
    <key name="home"
         qpos="0 -1.18 0 2.18 0 0.57 3.3161
               0 0.65 0.02 1 0 0 0"
         ctrl="0 -1.18 0 2.18 0 0.57 3.3161"
         mpos="0.05 0.85 0"/>
  </keyframe>
</mujoco>
