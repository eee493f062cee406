# Move the cart's tip onto the marker (within objects.success_distance_m along the rail).
task: reach
embodiment: cart
description: Move the cart so that its tip is over the green marker.
control_hz: 10          # 10 physics steps of 0.01 s
episode_steps: 50
keyframe: home
objects:
  success_distance_m: 0.01
randomize:
  marker_x: [-0.3, 0.35]
  marker_y: [0.0, 0.0]
