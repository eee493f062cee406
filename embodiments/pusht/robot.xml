<!--
  rsim PushT robot and world (include file; no T block, no keyframe).

  A planar scene in the spirit of gym-pusht (shared/reference/embodiments.md, section 4), rebuilt for MuJoCo:
  gym-pusht itself runs on pymunk. One round pusher on two slide joints over a 512 x 512-unit workspace.

  Units and frames
    - 1 PushT unit = 1 mm, so the workspace is 0.512 m square.
    - PushT's frame has y pointing DOWN the image (pygame screen coordinates). MuJoCo's world is right-handed
      with z up and the `top` camera looks straight down, so the world mirrors y:
          x_world = 0.001 * x_pusht          y_world = 0.001 * (512 - y_pusht)
      An angle theta in PushT is -theta in the world. With this mirror the `top` image matches gym-pusht's
      render: image right = +x, image down = PushT +y, PushT (0, 0) at the top-left corner.
    - The action is PushT's absolute pusher target in [0, 512]^2; robot.yaml maps it onto ctrl (metres):
          ctrl_x = 0.001 * a_x          ctrl_y = -0.001 * a_y + 0.512

  Physics (see NOTES.md for the derivation)
    - Gravity is off (option gravity = 0): the scene is a plane seen from above, nothing rests on the table and
      the table does not collide. The T block in the task scene moves only in x, y and about z anyway.
    - Pusher: a sphere of radius 0.015 m (15 units) centred at z = 0.01, the mid-height of the block's boxes,
      so its cross-section in the contact plane is PushT's circle. Mass 10 kg on slide joints whose qpos is the
      world coordinate itself (joint ref = the body position).
    - Servos reproduce gym-pusht's PD law acc = 100 (target - pos) - 20 vel for the pusher's mass m = 10 kg:
      kp = 100 m = 1000 N/m, kv = 20 m = 200 N s/m (the law is the same in any length unit, since both gains
      act on lengths). ctrlrange [0, 0.512] = the action's [0, 512].
    - Collision bits (contype / conaffinity): walls 1 / 1; pusher 2 / 2; the T block (task scene) 3 / 3.
      So the block hits the walls and the pusher, and the pusher passes through the walls like gym-pusht's
      kinematic agent. The table and the goal marker do not collide (0 / 0).
    - Walls: gym-pusht's segments at 5 and 506 units with radius 2, as boxes whose inner faces are at 7 and
      504 units.

  Camera `top`: orthographic, straight down at the workspace centre, 0.512 m tall, so a square image shows
  exactly the 512 x 512 workspace, as gym-pusht's 96 x 96 observation does.
-->
<mujoco model="rsim_pusht_robot">
  <compiler angle="radian" autolimits="true"/>
  <!-- gym-pusht's timing: 0.01 s physics step, 10 per 10 Hz control step. implicitfast integrates the
       servos' kv and the block's joint damping implicitly. -->
  <option timestep="0.01" integrator="implicitfast" gravity="0 0 0"/>

  <visual>
    <global offwidth="680" offheight="680"/>
    <headlight ambient="0.55 0.55 0.55" diffuse="0.45 0.45 0.45" specular="0 0 0"/>
    <quality shadowsize="0"/>
  </visual>

  <statistic center="0.256 0.256 0" extent="0.6"/>

  <default>
    <default class="wall">
      <geom type="box" contype="1" conaffinity="1" rgba="0.83 0.83 0.83 1"/>
    </default>
  </default>

  <worldbody>
    <!-- White board under the workspace: visual only (the plane has no gravity, nothing rests on it). -->
    <geom name="table" type="box" pos="0.256 0.256 -0.005" size="0.5 0.5 0.005" contype="0" conaffinity="0"
          rgba="1 1 1 1"/>
    <!-- Walls, 4 units thick, 0.04 m tall (taller than the block, so block-wall contacts are side contacts). -->
    <geom name="wall_left" class="wall" pos="0.005 0.2555 0.02" size="0.002 0.2525 0.02"/>
    <geom name="wall_right" class="wall" pos="0.506 0.2555 0.02" size="0.002 0.2525 0.02"/>
    <geom name="wall_bottom" class="wall" pos="0.2555 0.006 0.02" size="0.2525 0.002 0.02"/>
    <geom name="wall_top" class="wall" pos="0.2555 0.507 0.02" size="0.2525 0.002 0.02"/>

    <camera name="top" mode="fixed" projection="orthographic" fovy="0.512" pos="0.256 0.256 1"
            xyaxes="1 0 0 0 1 0"/>

    <!-- The pusher starts at gym-pusht's (256, 400): world (0.256, 0.112). -->
    <body name="pusher" pos="0.256 0.112 0.01">
      <joint name="pusher_x" type="slide" axis="1 0 0" ref="0.256"/>
      <joint name="pusher_y" type="slide" axis="0 1 0" ref="0.112"/>
      <geom name="pusher" type="sphere" size="0.015" mass="10" contype="2" conaffinity="2" condim="3"
            friction="1 0.005 0.0001" rgba="0.255 0.412 0.882 1"/>
    </body>
  </worldbody>

  <actuator>
    <position name="pusher_x" joint="pusher_x" group="1" kp="1000" kv="200" ctrlrange="0 0.512"/>
    <position name="pusher_y" joint="pusher_y" group="1" kp="1000" kv="200" ctrlrange="0 0.512"/>
  </actuator>
</mujoco>
