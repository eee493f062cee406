<!--
  rsim Franka pick_place (LIBERO-style): the shared Panda and table plus a free cube and a free basket.
  Cube: 0.05 m edge (half-size 0.025), 0.08 kg, red.
  Basket: a low open box, inner 0.16 x 0.16 m, walls 0.01 m thick and 0.06 m high on a 0.006 m floor
          (outer 0.18 x 0.18 x 0.066 m), 0.35 kg, free on the table.
  Task code draws the cube's (x, y, yaw) and the basket's (x, y) from the seed through their free joints.
-->
<mujoco model="rsim_franka_panda_pick_place">
  <!-- MuJoCo resolves include paths against the directory of the top-level model file, which is this one. -->
  <include file="../robot.xml"/>

  <default>
    <default class="basket">
      <geom type="box" contype="2" conaffinity="15" condim="3" friction="0.8 0.005 0.0001" rgba="0.55 0.38 0.2 1"/>
    </default>
  </default>

  <worldbody>
    <body name="cube" pos="0.5 -0.15 0.025">
      <freejoint name="cube_joint"/>
      <geom name="cube" type="box" size="0.025 0.025 0.025" mass="0.08" rgba="0.85 0.12 0.1 1"
            contype="2" conaffinity="15" condim="4" friction="1 0.01 0.001"/>
    </body>
    <!-- Basket frame at the centre of its floor's underside: floor top at z 0.006, rim at z 0.066. -->
    <body name="basket" pos="0.5 0.17 0">
      <freejoint name="basket_joint"/>
      <geom name="basket_floor" class="basket" pos="0 0 0.003" size="0.09 0.09 0.003" mass="0.11"/>
      <geom name="basket_wall_px" class="basket" pos=" 0.085 0 0.036" size="0.005 0.09 0.03" mass="0.06"/>
      <geom name="basket_wall_nx" class="basket" pos="-0.085 0 0.036" size="0.005 0.09 0.03" mass="0.06"/>
      <geom name="basket_wall_py" class="basket" pos="0  0.085 0.036" size="0.08 0.005 0.03" mass="0.06"/>
      <geom name="basket_wall_ny" class="basket" pos="0 -0.085 0.036" size="0.08 0.005 0.03" mass="0.06"/>
    </body>
  </worldbody>

  <keyframe>
    <!-- qpos: arm (7), fingers (2), cube free joint (7), basket free joint (7).
         ctrl: arm (7), gripper opening in metres (0.04 = open). -->
    <key name="home"
         qpos="0 0 0 -1.57079 0 1.57079 -0.7853 0.04 0.04
               0.5 -0.15 0.025 1 0 0 0
               0.5 0.17 0 1 0 0 0"
         ctrl="0 0 0 -1.57079 0 1.57079 -0.7853 0.04"/>
  </keyframe>
</mujoco>
