# SimplerEnv Bridge "put the spoon on the towel"-like (benchmarks.md §1.5) on rsim's WidowX 250 s: pick the
# spoon-sized bar and put it down on the towel. Control at 5 Hz (SimplerEnv / Bridge): 100 physics steps of
# 0.002 s; 60 steps (SimplerEnv's cap for spoon on towel). Reward stages: 1 a finger touches the spoon; 2 both
# fingers touch it; 3 both touch it and it is off the table; 4 (success) the spoon rests on the towel and is
# released: its centre lies inside the towel's rectangle (towel frame), it touches the towel, its centre is at
# most 0.01 m above its resting height on the towel top, and no finger touches it. Success is judged at every
# step (any step succeeds); rsim also records success at the end, which is SimplerEnv's convention.
task: put_on_towel
embodiment: widowx
description: Put the spoon on the towel.
scene: scene.xml
control_hz: 5           # 100 physics steps of 0.002 s
episode_steps: 60       # SimplerEnv's cap for spoon on towel
keyframe: home
objects:
  spoon: {size_m: [0.09, 0.022, 0.016], mass_kg: 0.03}
  towel: {size_m: [0.15, 0.15, 0.004], mass_kg: 0.04}
  rest_tolerance_m: 0.01
randomize:
  spoon_x: [0.22, 0.32]
  spoon_y: [0.06, 0.14]
  spoon_yaw: [-0.5, 0.5]
  towel_x: [0.22, 0.32]
  towel_y: [-0.14, -0.08]
  towel_yaw: [-0.3, 0.3]
