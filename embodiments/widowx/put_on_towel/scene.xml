<!--
  rsim WidowX put_on_towel (SimplerEnv Bridge "put the spoon on the towel"-like): the shared robot and world plus
  two free bodies.
    - spoon: a spoon-sized bar, a box 0.09 x 0.022 x 0.016 m (half-sizes 0.045 0.011 0.008), 0.03 kg, long axis along
      its body x; nominal rest at (0.27, 0.10).
    - towel: a thin flat cloth, a box 0.15 x 0.15 x 0.004 m (half-sizes 0.075 0.075 0.002), 0.04 kg; nominal rest at
      (0.27, -0.11).
  Task code randomises both through their free joints: spoon x in [0.22, 0.32], y in [0.06, 0.14], yaw in
  [-0.5, 0.5] rad; towel x in [0.22, 0.32], y in [-0.14, -0.08], yaw in [-0.3, 0.3] rad. The two areas never
  overlap, so the spoon never starts on the towel.
-->
<mujoco model="rsim_widowx_put_on_towel">
  <include file="../robot.xml"/>

  <worldbody>
    <body name="spoon" pos="0.27 0.1 0.008">
      <freejoint name="spoon_joint"/>
      <geom name="spoon" type="box" size="0.045 0.011 0.008" mass="0.03" rgba="0.78 0.8 0.84 1"
            contype="2" conaffinity="15" condim="4" friction="1 0.01 0.001"/>
    </body>
    <body name="towel" pos="0.27 -0.11 0.002">
      <freejoint name="towel_joint"/>
      <geom name="towel" type="box" size="0.075 0.075 0.002" mass="0.04" rgba="0.85 0.55 0.2 1"
            contype="2" conaffinity="15" condim="4" friction="1.5 0.01 0.001"/>
    </body>
  </worldbody>

  <keyframe>
    <!-- qpos: arm (6), left_finger, right_finger, spoon free joint (7), towel free joint (7).
         ctrl: arm (6), gripper (left_finger target). The Menagerie `home` (gripper closed). -->
    <key name="home"
         qpos="0 -0.96 1.16 0 -0.3 0 0.015 -0.015
               0.27 0.1 0.008 1 0 0 0
               0.27 -0.11 0.002 1 0 0 0"
         ctrl="0 -0.96 1.16 0 -0.3 0 0.015"/>
  </keyframe>
</mujoco>
