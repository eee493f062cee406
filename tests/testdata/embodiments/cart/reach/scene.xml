<mujoco model="rsim_test_cart_reach">
  <include file="../robot.xml"/>
  <worldbody>
    <body name="marker" mocap="true" pos="0.3 0 0.001">
      <geom type="cylinder" size="0.02 0.001" contype="0" conaffinity="0" rgba="0.2 0.8 0.2 1"/>
    </body>
  </worldbody>
  <keyframe>
    <key name="home" qpos="0" ctrl="0" mpos="0.3 0 0.001"/>
  </keyframe>
</mujoco>
