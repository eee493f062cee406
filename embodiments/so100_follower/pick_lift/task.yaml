# Pick and lift on rsim's SO-100 (an OpenRAL/robosuite-Lift-like task on the SO-arm, benchmarks.md §1.7): grasp the
# 2.5 cm cube from the table and lift it. Control at 30 Hz (LeRobot's recording default): 20 physics steps of
# 1/600 s. Reward stages: 1 a jaw touches the cube; 2 both jaws touch it; 3 both touch it and it is off the table;
# 4 (success) a jaw touches it, it is off the table and its centre is at least 0.05 m above its rest height
# (0.0125 m). Success is judged at every control step (any step succeeds).
task: pick_lift
embodiment: so100_follower
description: Pick up the 2.5 cm red cube from the table and lift it at least 5 cm.
scene: scene.xml
control_hz: 30          # 20 physics steps of 1/600 s
episode_steps: 150      # 5 s
keyframe: home
objects:
  cube: {size_m: [0.025, 0.025, 0.025], mass_kg: 0.02}
  lift_height_m: 0.05
randomize:
  cube_x: [-0.08, 0.08]
  cube_y: [-0.25, -0.16]
  cube_yaw: [-0.6, 0.6]
