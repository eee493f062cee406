# rsim's ALOHA transfer-cube suite: ACT's protocol (50 seeded episodes, 400 steps at 50 Hz) on
# rsim's own scene. Its id is not gym-aloha's: a score here is not a gym-aloha score.
id: rsim_aloha_transfer_cube
description: Right arm picks the 4 cm cube and hands it to the left arm (ALOHA, rsim scene).
embodiment: aloha
tasks: [transfer_cube]
episodes: 50
base_seed: 1000
max_steps: 400
render:
  width: 640
  height: 480
  shadows: false
  msaa_samples: 0
