<!--
  rsim ALOHA Insertion: the shared robot and world plus a free socket and a free peg.
  Peg:    a 0.12 m long box with a 0.020 x 0.020 m cross-section, 0.05 kg.
  Socket: a square tube along its local x, walls 0.006 m thick, inner opening 0.026 x 0.026 m (outer
          0.038 x 0.038 m), 0.08 m deep from the mouth (local x = +0.04) to the bottom plate (x = -0.04 .. -0.046),
          open end facing +x (towards the peg); 0.051 kg in all. Only the lower wall rests on the table.
  Clearance: 0.026 - 0.020 = 0.006 m, i.e. 3 mm per side.
  Pin:    a 0.030 m long, 0.010 x 0.010 m box on the inside of the bottom plate, centred in the opening;
          its tip is 0.050 m inside the socket mouth, so the peg touches `pin` after 5 cm of insertion.
  Nominal poses: socket at (-0.15, 0.5), peg at (0.15, 0.5), both resting on the table. Task code randomises
  peg x in [0.1, 0.2], socket x in [-0.2, -0.1], both y in [0.4, 0.6] through `peg_joint` / `socket_joint`.
-->
<mujoco model="rsim_aloha_insertion">
  <!-- MuJoCo resolves include paths against the directory of the top-level model file, which is this one. -->
  <include file="../robot.xml"/>

  <default>
    <default class="object">
      <geom type="box" contype="2" conaffinity="15" condim="4" friction="1 0.01 0.001"/>
    </default>
  </default>

  <worldbody>
    <body name="socket" pos="-0.15 0.5 0.019">
      <freejoint name="socket_joint"/>
      <geom name="socket_wall_lower" class="object" pos="-0.003 0 -0.016" size="0.043 0.019 0.003" mass="0.012" rgba="0.15 0.3 0.85 1"/>
      <geom name="socket_wall_upper" class="object" pos="-0.003 0  0.016" size="0.043 0.019 0.003" mass="0.012" rgba="0.15 0.3 0.85 1"/>
      <geom name="socket_wall_front" class="object" pos="0 -0.016 0" size="0.04 0.003 0.013" mass="0.010" rgba="0.15 0.3 0.85 1"/>
      <geom name="socket_wall_back"  class="object" pos="0  0.016 0" size="0.04 0.003 0.013" mass="0.010" rgba="0.15 0.3 0.85 1"/>
      <geom name="socket_bottom"     class="object" pos="-0.043 0 0" size="0.003 0.019 0.013" mass="0.005" rgba="0.15 0.3 0.85 1"/>
      <geom name="pin"               class="object" pos="-0.025 0 0" size="0.015 0.005 0.005" mass="0.002" rgba="0.95 0.8 0.1 1"/>
    </body>
    <body name="peg" pos="0.15 0.5 0.01">
      <freejoint name="peg_joint"/>
      <geom name="peg" class="object" size="0.06 0.01 0.01" mass="0.05" rgba="0.85 0.1 0.1 1"/>
    </body>
  </worldbody>

  <keyframe>
    <!-- qpos: left arm (6) + fingers (2), right arm (6) + fingers (2), socket free joint (7), peg free joint (7).
         ctrl: left arm (6), left gripper, right arm (6), right gripper. -->
    <key name="home"
         qpos="0 -0.96 1.16 0 -0.3 0 0.02239 -0.02239
               0 -0.96 1.16 0 -0.3 0 0.02239 -0.02239
               -0.15 0.5 0.019 1 0 0 0
               0.15 0.5 0.01 1 0 0 0"
         ctrl="0 -0.96 1.16 0 -0.3 0 0.02239
               0 -0.96 1.16 0 -0.3 0 0.02239"/>
  </keyframe>
</mujoco>
