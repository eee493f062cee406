# Meta-World 3.1.1's peg-insert-side-v3, one of MT10's ten tasks, on Meta-World's own scene (loaded from its
# wheel, unmodified and hash-checked), under its benchmark's name. Episode i starts where
# Meta-World's own reset left MT10(seed=1000)'s variation i (the ledger, whose sha256 is pinned
# below and recorded with every result); the step, observation and success are Meta-World's, held
# to its own episodes by the parity test below. 500 steps (max_path_length), success at any step.
id: metaworld_peg_insert_side
description: The gripper inserts the peg sideways into the box's hole (Meta-World's peg-insert-side-v3 on its own scene).
embodiment: sawyer
tasks: [peg_insert_side_metaworld]
episodes: 50
base_seed: 1000
max_steps: 500
reference:
  benchmark: Meta-World MT10 peg-insert-side-v3
  package: metaworld
  version: 3.1.1
  protocol: "metaworld.MT10(seed=1000): episode i on variation i of the task's 50 (seed 1000 + i names the ledger entry), 500 control steps at 80 Hz (frame_skip 5), success when info['success'] is set at any step"
  scene_sha256:
    ../.deps/metaworld-3.1.1/assets/sawyer_xyz/sawyer_peg_insertion_side.xml: a001c569cf11268ddad29a026ed3b1d00c81262139c5f0b9835f2c92a6d1434b
    sawyer/metaworld_assets.sha256: dc1cb0be9fe855360280d5a44d4d00d12662fbffe644e55072d2d692d75c6caf
    sawyer/metaworld_ledger/peg_insert_side.json: 6a833c79ffa8659ecb788db246939ca99578745485ac4258053163cf3acf9df6
  parity_test: Tasks/MetaWorldParity.OnTheSameMujocoRsimIsMetaWorldStepForStep
