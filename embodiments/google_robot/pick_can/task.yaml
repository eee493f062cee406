# SimplerEnv's "pick coke can" (benchmarks.md §1.5) on rsim's Google Robot: grasp the can standing on the table
# and lift it. Control at 3 Hz (80 physics steps of 1/240 s), 80 steps as SimplerEnv caps coke can episodes.
# Reward stages: 1 a finger touches the can; 2 both fingers touch it; 3 both touch it and it is off the table;
# 4 (success) both fingers touch it and its bottom is at least 0.05 m above the table top. Success is judged
# at every control step (any step succeeds), i.e. lifted and held for at least one control step.
task: pick_can
embodiment: google_robot
description: Pick up the coke can from the table and lift it at least 5 cm.
scene: scene.xml
control_hz: 3           # 80 physics steps of 1/240 s
episode_steps: 80       # SimplerEnv's cap for coke can
keyframe: home
objects:
  can: {radius_m: 0.033, height_m: 0.122, mass_kg: 0.35}
  table_top_z_m: 0.75
  lift_height_m: 0.05
randomize:
  can_x: [0.50, 0.65]
  can_y: [-0.20, 0.05]
