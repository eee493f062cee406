<!--
  rsim PushT: the shared pusher and world plus gym-pusht's T block and its goal marker.

  T block (PushT units; 1 unit = 1 mm): a bar 120 x 30 at local y in [0, 30] and a stem 30 x 90 at local
  y in [30, 120], both centred on local x = 0; the block frame is PushT's body origin (the middle of the
  bar's outer edge). Because the world mirrors PushT's y axis (see ../robot.xml), the boxes sit at local
  y in [-0.03, 0] and [-0.12, -0.03] here. Each box is 0.02 m tall, centred at z = 0.01.
  Mass 1 kg; like gym-pusht the centre of mass is the mean of the two box centroids, (0, 45) units, and the
  z inertia is gym-pusht's (twice the bar's moment about the block origin): 2 * (1 * (0.12^2 + 0.03^2) / 12
  + 1 * 0.015^2) = 0.003 kg m^2.
  Joints: block_x, block_y (slides, qpos = the block origin's world coordinate at angle 0) and block_theta
  (hinge about z through the centre of mass). No free joint: the block cannot leave the plane, so gravity
  could not act on it even if it were on.
  Damping stands in for pymunk's space damping 0, which zeroes every body's velocity each step and makes
  gym-pusht quasi-static: 40 N s/m on the slides and 40 * 0.003 = 0.12 N m s on the hinge (a 25 ms time
  constant for the 1 kg block), so the block stops within about 25 ms once the pusher leaves it.

  Goal marker: gym-pusht's goal pose (256, 256, pi/4) in PushT, i.e. world (0.256, 0.256, -pi/4), drawn as the
  same two boxes, 1 mm thin, under the block and visual only (contype / conaffinity 0).

  Keyframe `home`: gym-pusht's start: pusher (256, 400), block (256, 300, 0). The task's reset draws new
  poses from the seed.
-->
<mujoco model="rsim_pusht_push_t">
  <!-- MuJoCo resolves include paths against the directory of the top-level model file, which is this one. -->
  <include file="../robot.xml"/>

  <worldbody>
    <body name="block" pos="0.256 0.212 0.01">
      <inertial pos="0 -0.045 0" mass="1" diaginertia="0.002 0.002 0.003"/>
      <joint name="block_x" type="slide" axis="1 0 0" ref="0.256" damping="40"/>
      <joint name="block_y" type="slide" axis="0 1 0" ref="0.212" damping="40"/>
      <joint name="block_theta" type="hinge" axis="0 0 1" pos="0 -0.045 0" damping="0.12"/>
      <geom name="block_bar" type="box" pos="0 -0.015 0" size="0.06 0.015 0.01" contype="3" conaffinity="3"
            condim="3" friction="1 0.005 0.0001" rgba="0.467 0.533 0.6 1"/>
      <geom name="block_stem" type="box" pos="0 -0.075 0" size="0.015 0.045 0.01" contype="3"
            conaffinity="3" condim="3" friction="1 0.005 0.0001" rgba="0.467 0.533 0.6 1"/>
    </body>

    <body name="goal" pos="0.256 0.256 0.0005" euler="0 0 -0.785398163397448">
      <geom name="goal_bar" type="box" pos="0 -0.015 0" size="0.06 0.015 0.0005" contype="0" conaffinity="0"
            rgba="0.565 0.933 0.565 1"/>
      <geom name="goal_stem" type="box" pos="0 -0.075 0" size="0.015 0.045 0.0005" contype="0"
            conaffinity="0" rgba="0.565 0.933 0.565 1"/>
    </body>
  </worldbody>

  <keyframe>
    <!-- qpos: pusher_x, pusher_y, block_x, block_y, block_theta. ctrl: pusher_x, pusher_y. -->
    <key name="home" qpos="0.256 0.112 0.256 0.212 0" ctrl="0.256 0.112"/>
  </keyframe>
</mujoco>
