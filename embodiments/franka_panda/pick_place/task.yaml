# LIBERO-style pick and place on rsim's Franka Panda (benchmarks.md §1.3): pick the cube up and
# put it into the basket. Reward stages 0-3; success (stage 3) when the cube rests inside the
# basket and the gripper has let go of it.
task: pick_place
embodiment: franka_panda
description: Pick up the 5 cm red cube and place it into the basket.
scene: scene.xml
control_hz: 20          # 25 physics steps of 0.002 s (robosuite / LIBERO control rate)
episode_steps: 300      # 15 s; LIBERO caps its suites at 220-300 steps (libero_10 520)
keyframe: home
objects:
  cube: {size_m: [0.05, 0.05, 0.05], mass_kg: 0.08}
  basket: {size_m: [0.18, 0.18, 0.066], inner_size_m: [0.16, 0.16], wall_height_m: 0.06, mass_kg: 0.35}
randomize:
  cube_x: [0.42, 0.6]
  cube_y: [-0.25, -0.08]
  cube_yaw: [-0.6, 0.6]
  basket_x: [0.42, 0.6]
  basket_y: [0.1, 0.25]
