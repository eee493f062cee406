# Meta-World 3.1.1's drawer-open-v3, one of MT10's ten tasks, on Meta-World's own scene (loaded from its
# wheel, unmodified and hash-checked), under its benchmark's name. Episode i starts where
# Meta-World's own reset left MT10(seed=1000)'s variation i (the ledger, whose sha256 is pinned
# below and recorded with every result); the step, observation and success are Meta-World's, held
# to its own episodes by the parity test below. 500 steps (max_path_length), success at any step.
id: metaworld_drawer_open
description: The hand pulls the drawer open by its handle (Meta-World's drawer-open-v3 on its own scene).
embodiment: sawyer
tasks: [drawer_open_metaworld]
episodes: 50
base_seed: 1000
max_steps: 500
reference:
  benchmark: Meta-World MT10 drawer-open-v3
  package: metaworld
  version: 3.1.1
  protocol: "metaworld.MT10(seed=1000): episode i on variation i of the task's 50 (seed 1000 + i names the ledger entry), 500 control steps at 80 Hz (frame_skip 5), success when info['success'] is set at any step"
  scene_sha256:
    ../.deps/metaworld-3.1.1/assets/sawyer_xyz/sawyer_drawer.xml: 2a2f29aa47ab399e16fe69c5428d2e14777842baf3e27b68a5b28884d1e14d59
    sawyer/metaworld_assets.sha256: dc1cb0be9fe855360280d5a44d4d00d12662fbffe644e55072d2d692d75c6caf
    sawyer/metaworld_ledger/drawer_open.json: 4f68fe58619df838b5bf130a85979434f8e819071ca22badaf5c3c6d3f484a75
  parity_test: Tasks/MetaWorldParity.OnTheSameMujocoRsimIsMetaWorldStepForStep
