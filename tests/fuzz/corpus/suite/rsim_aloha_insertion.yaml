# rsim's ALOHA insertion suite: ACT's protocol on rsim's own scene (peg into socket, mid-air).
id: rsim_aloha_insertion
description: Left arm picks the socket, right arm the peg; insert the peg until it touches the pin.
embodiment: aloha
tasks: [insertion]
episodes: 50
base_seed: 1000
max_steps: 400
render:
  width: 640
  height: 480
  shadows: false
  msaa_samples: 0
