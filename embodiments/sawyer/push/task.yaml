# Meta-World push-v3-like task on rsim's Sawyer (benchmarks.md §1.4): push the puck onto the
# goal marked on the table. Success when the puck's centre is within 0.05 m (in the table plane)
# of the goal; reward 1 at success, else 0.5 * clip(1 - (d - 0.05) / 0.3, 0, 1).
task: push
embodiment: sawyer
description: Push the red puck onto the green goal disc on the table.
scene: scene.xml
control_hz: 80          # 5 physics steps of 0.0025 s (Meta-World's frame_skip 5)
episode_steps: 500      # Meta-World's max_path_length
keyframe: home
objects:
  puck: {radius_m: 0.025, height_m: 0.04, mass_kg: 0.1}
  goal: {radius_m: 0.05, success_distance_m: 0.05}
randomize:              # Meta-World push-v3's ranges
  puck_x: [-0.1, 0.1]
  puck_y: [0.6, 0.7]
  goal_x: [-0.1, 0.1]
  goal_y: [0.8, 0.9]
