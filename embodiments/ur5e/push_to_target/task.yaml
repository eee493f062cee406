# Push a block to a goal marker on rsim's UR5e (a tabletop push in the style of OpenRAL's tabletop_push,
# benchmarks.md §1.7; 20 Hz control as in robosuite). The arm carries a flat pusher on its flange, no gripper.
# Reward: 1 on success; otherwise 0.5 * max(0, 1 - d / 0.3), d the block-goal distance in the table plane (m).
# Success: the block centre within 0.05 m of the goal centre (in x-y) while the block rests on the table
# (centre height within 0.01 m of 0.025 m).
task: push_to_target
embodiment: ur5e
description: Push the 5 cm red block onto the green goal disc (within 5 cm) with the flat pusher.
scene: scene.xml
control_hz: 20          # 25 physics steps of 0.002 s
episode_steps: 200      # 10 s
keyframe: home
objects:
  block: {size_m: [0.05, 0.05, 0.05], mass_kg: 0.2}
  goal: {radius_m: 0.05}
  success_distance_m: 0.05
randomize:
  block_x: [0.40, 0.50]
  block_y: [-0.15, 0.15]
  goal_x: [0.60, 0.70]
  goal_y: [-0.15, 0.15]
