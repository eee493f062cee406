# Meta-World 3.1.1's reach-v3, one of MT10's ten tasks, on Meta-World's own scene (loaded from its
# wheel, unmodified and hash-checked), under its benchmark's name. Episode i starts where
# Meta-World's own reset left MT10(seed=1000)'s variation i (the ledger, whose sha256 is pinned
# below and recorded with every result); the step and success are Meta-World's, held to its own
# episodes by the parity test below. 500 steps (max_path_length), success at any step.
id: metaworld_reach
description: The hand reaches a goal point (Meta-World's reach-v3 on its own scene).
embodiment: sawyer
tasks: [reach_metaworld]
episodes: 50
base_seed: 1000
max_steps: 500
reference:
  benchmark: Meta-World MT10 reach-v3
  package: metaworld
  version: 3.1.1
  protocol: "metaworld.MT10(seed=1000): episode i on variation i of the task's 50 (seed 1000 + i names the ledger entry), 500 control steps at 80 Hz (frame_skip 5), success when info['success'] is set at any step"
  scene_sha256:
    ../.deps/metaworld-3.1.1/assets/sawyer_xyz/sawyer_reach_v3.xml: bc0427293317164af71c82e9fd41a5fa568c3185a97d92da8e57e4e39254361c
    sawyer/metaworld_assets.sha256: dc1cb0be9fe855360280d5a44d4d00d12662fbffe644e55072d2d692d75c6caf
    sawyer/metaworld_ledger/reach.json: c94f5e4926aa9de7460497cf418195b41418b3182a4407998e0e0c1b684eec7e
  parity_test: Tasks/MetaWorldParity.OnTheSameMujocoRsimIsMetaWorldStepForStep
