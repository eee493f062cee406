# gym-pusht's PushT on rsim's planar scene (benchmarks.md 1.2): push the T block onto the goal
# pose (256, 256, pi/4). Reward = coverage of the goal T by the block (exact polygon
# intersection), in [0, 1]; success when the coverage reaches 0.95 (gym-pusht: reward =
# clip(coverage / 0.95, 0, 1), success at coverage > 0.95).
task: push_t
embodiment: pusht
description: Push the T block so that it covers the green goal T (coverage >= 0.95).
scene: scene.xml
control_hz: 10          # 10 physics steps of 0.01 s (gym-pusht's timing)
episode_steps: 300      # gym-pusht's max_episode_steps
keyframe: home
objects:
  # Sizes in m (1 PushT unit = 1 mm); the block's frame is the middle of the bar's outer edge.
  t_block: {bar_m: [0.12, 0.03], stem_m: [0.03, 0.09], height_m: 0.02, mass_kg: 1.0}
  pusher: {radius_m: 0.015, mass_kg: 10.0}
  goal: {pose_pusht: [256, 256, 0.785398], note: "the scene's goal marker; the task reads it there"}
# In PushT units (integers drawn in [lo, hi), like numpy's randint) and radians, from the seed,
# in this order: pusher x, pusher y, block x, block y, block angle ~ N(mean, std).
randomize:
  pusher_x: [50, 450]
  pusher_y: [50, 450]
  block_x: [100, 400]
  block_y: [100, 400]
  block_angle_normal: [0.0, 1.0]
