<!-- A throw-away test embodiment (docs/adding-an-embodiment.md): a cart on one rail, moved by a
     position servo. It exists to prove that an embodiment is one folder; it never ships. -->
<mujoco model="rsim_test_cart">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.01" integrator="implicitfast"/>
  <visual><global offwidth="160" offheight="120"/></visual>
  <worldbody>
    <light pos="0 0 2"/>
    <geom name="floor" type="plane" size="1 1 0.1" rgba="0.7 0.7 0.7 1"/>
    <camera name="side" pos="0 -1.2 0.4" xyaxes="1 0 0 0 0.3 1"/>
    <body name="cart" pos="0 0 0.05">
      <joint name="rail" type="slide" axis="1 0 0" range="-0.5 0.5" damping="5"/>
      <geom name="cart" type="box" size="0.05 0.05 0.05" mass="1" rgba="0.2 0.4 0.8 1"/>
      <site name="tip" pos="0.05 0 0"/>
    </body>
  </worldbody>
  <actuator>
    <position name="rail" joint="rail" kp="50" kv="10" ctrlrange="-0.5 0.5" group="1"/>
  </actuator>
</mujoco>
