# Meta-World 3.1.1's pick-place-v3, one of MT10's ten tasks, on Meta-World's own scene (loaded from its
# wheel, unmodified and hash-checked), under its benchmark's name. Episode i starts where
# Meta-World's own reset left MT10(seed=1000)'s variation i (the ledger, whose sha256 is pinned
# below and recorded with every result); the step and success are Meta-World's, held to its own
# episodes by the parity test below. 500 steps (max_path_length), success at any step.
id: metaworld_pick_place
description: The gripper picks the puck and places it at the goal (Meta-World's pick-place-v3 on its own scene).
embodiment: sawyer
tasks: [pick_place_metaworld]
episodes: 50
base_seed: 1000
max_steps: 500
reference:
  benchmark: Meta-World MT10 pick-place-v3
  package: metaworld
  version: 3.1.1
  protocol: "metaworld.MT10(seed=1000): episode i on variation i of the task's 50 (seed 1000 + i names the ledger entry), 500 control steps at 80 Hz (frame_skip 5), success when info['success'] is set at any step"
  scene_sha256:
    ../.deps/metaworld-3.1.1/assets/sawyer_xyz/sawyer_pick_place_v3.xml: aa58548b2b1dab4a29ad466abb2b840159244816b5df1030657feb06202f19ed
    sawyer/metaworld_assets.sha256: dc1cb0be9fe855360280d5a44d4d00d12662fbffe644e55072d2d692d75c6caf
    sawyer/metaworld_ledger/pick_place.json: f095dee5e3419bc7787377cb4e8feef471e2f0de22bb3374ed42bc88a6de95c8
  parity_test: Tasks/MetaWorldParity.OnTheSameMujocoRsimIsMetaWorldStepForStep
