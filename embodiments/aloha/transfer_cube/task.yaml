# ACT's TransferCube on rsim's ALOHA (benchmarks.md §1.1): the right arm picks the cube and hands
# it to the left gripper. Reward stages 0-4 from contacts; success when stage 4 is reached.
task: transfer_cube
embodiment: aloha
description: Right arm picks the 4 cm red cube and hands it to the left gripper, mid-air.
scene: scene.xml
control_hz: 50          # 10 physics steps of 0.002 s
episode_steps: 400      # ACT's horizon (gym-aloha registers 300)
keyframe: home
objects:
  cube: {size_m: [0.04, 0.04, 0.04], mass_kg: 0.05}
randomize:
  cube_x: [0.0, 0.2]
  cube_y: [0.4, 0.6]
