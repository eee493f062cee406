# gym-aloha's AlohaInsertion-v0 as lerobot's lerobot-eval runs it, on gym-aloha 0.1.5's own scene (loaded from
# its wheel, unmodified and hash-checked): the benchmark people cite for ALOHA, under its own name.
# rsim's episodes are held equal to gym-aloha's own by the parity test below (same initial state
# to the bit, same qpos and qvel at every step, same rewards). 50 episodes as lerobot-eval's
# default; a model-card number takes 500 (--episodes 500, a smoke run as far as --record goes).
# gym-aloha renders through dm_control with the scene's own visual settings (4x MSAA, shadows):
# so does this suite. rsim_aloha_insertion stays rsim's own scene.
id: aloha_insertion
description: Both arms pick up peg and socket and insert the peg mid-air (gym-aloha's own scene).
embodiment: aloha
tasks: [insertion_gym_aloha]
episodes: 50
base_seed: 1000
max_steps: 400
render:
  width: 640
  height: 480
  shadows: true
  msaa_samples: 4
reference:
  benchmark: gym-aloha AlohaInsertion-v0
  package: gym-aloha
  version: 0.1.5
  protocol: lerobot-eval's; episode i on seed 1000 + i, 400 control steps at 50 Hz (gym-aloha registers 300), success when the reward reaches 4 of 4 at any step
  scene_sha256:
    ../.deps/gym_aloha-0.1.5/assets/bimanual_viperx_insertion.xml: 64ae65114b74aa6d9cd12c27cbd50e961c5cf027792a814898e1ce32661a7fbb
    aloha/gym_aloha_assets.sha256: fe92437049007948224da71cbc5ff0ffdda94ff80a1abc78084db697a1773304
  parity_test: Fixtures/GymAlohaParityTest.RsimReplaysGymAlohasEpisode
