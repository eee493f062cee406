# Meta-World 3.1.1's push-v3, one of MT10's ten tasks, on Meta-World's own scene (loaded from its
# wheel, unmodified and hash-checked), under its benchmark's name. Episode i starts where
# Meta-World's own reset left MT10(seed=1000)'s variation i (the ledger, whose sha256 is pinned
# below and recorded with every result); the step and success are Meta-World's, held to its own
# episodes by the parity test below. 500 steps (max_path_length), success at any step.
id: metaworld_push
description: The hand pushes the puck onto a goal (Meta-World's push-v3 on its own scene).
embodiment: sawyer
tasks: [push_metaworld]
episodes: 50
base_seed: 1000
max_steps: 500
reference:
  benchmark: Meta-World MT10 push-v3
  package: metaworld
  version: 3.1.1
  protocol: "metaworld.MT10(seed=1000): episode i on variation i of the task's 50 (seed 1000 + i names the ledger entry), 500 control steps at 80 Hz (frame_skip 5), success when info['success'] is set at any step"
  scene_sha256:
    ../.deps/metaworld-3.1.1/assets/sawyer_xyz/sawyer_push_v3.xml: 8c4bf7169be4f3c666811930aa13682e755b43a8e6e8186265a0a8e9815ae502
    sawyer/metaworld_assets.sha256: dc1cb0be9fe855360280d5a44d4d00d12662fbffe644e55072d2d692d75c6caf
    sawyer/metaworld_ledger/push.json: 4e870f388e96abe7165aeb9cf85917f9b41f50a58f0f2dee396aa6b5bbca691c
  parity_test: Tasks/MetaWorldParity.OnTheSameMujocoRsimIsMetaWorldStepForStep
