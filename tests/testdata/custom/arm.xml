<!-- A small third-party rig for rsim's custom-embodiment tests: a 3-joint arm with a wrist camera,
     position servos in MJCF group 2. -->
<mujoco model="custom_arm">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002"/>
  <visual><global offwidth="320" offheight="240"/></visual>
  <worldbody>
    <light pos="0 0 2"/>
    <geom name="floor" type="plane" size="1 1 0.1" rgba="0.6 0.6 0.6 1"/>
    <body name="base" pos="0 0 0.05">
      <joint name="yaw" axis="0 0 1" range="-3 3"/>
      <geom type="cylinder" size="0.05 0.05" rgba="0.2 0.2 0.8 1"/>
      <body name="upper" pos="0 0 0.05">
        <joint name="pitch" axis="0 1 0" range="-1.5 1.5"/>
        <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.03"/>
        <body name="fore" pos="0.3 0 0">
          <joint name="elbow" axis="0 1 0" range="-2 2"/>
          <geom type="capsule" fromto="0 0 0 0.25 0 0" size="0.025"/>
          <camera name="wrist_cam" pos="0.25 0 0.05" xyaxes="0 -1 0 0.7 0 0.7" fovy="60"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="yaw" joint="yaw" kp="50" kv="5" group="2"/>
    <position name="pitch" joint="pitch" kp="50" kv="5" group="2"/>
    <position name="elbow" joint="elbow" kp="30" kv="3" group="2"/>
  </actuator>
</mujoco>
