# ACT's Insertion on rsim's ALOHA (benchmarks.md §1.1): the left arm picks the socket, the right
# arm the peg, and the peg goes into the socket mid-air until it touches the pin.
task: insertion
embodiment: aloha
description: Left arm picks the socket, right arm the peg; insert the peg mid-air until it touches the pin.
scene: scene.xml
control_hz: 50
episode_steps: 400
keyframe: home
objects:
  peg: {size_m: [0.12, 0.02, 0.02], mass_kg: 0.05}
  socket: {opening_m: [0.026, 0.026], clearance_per_side_m: 0.003, mass_kg: 0.051}
randomize:
  peg_x: [0.1, 0.2]
  socket_x: [-0.2, -0.1]
  y: [0.4, 0.6]
