# Meta-World 3.1.1's window-close-v3, one of MT10's ten tasks, on Meta-World's own scene (loaded from its
# wheel, unmodified and hash-checked), under its benchmark's name. Episode i starts where
# Meta-World's own reset left MT10(seed=1000)'s variation i (the ledger, whose sha256 is pinned
# below and recorded with every result); the step, observation and success are Meta-World's, held
# to its own episodes by the parity test below. 500 steps (max_path_length), success at any step.
id: metaworld_window_close
description: The hand slides the window shut (Meta-World's window-close-v3 on its own scene).
embodiment: sawyer
tasks: [window_close_metaworld]
episodes: 50
base_seed: 1000
max_steps: 500
reference:
  benchmark: Meta-World MT10 window-close-v3
  package: metaworld
  version: 3.1.1
  protocol: "metaworld.MT10(seed=1000): episode i on variation i of the task's 50 (seed 1000 + i names the ledger entry), 500 control steps at 80 Hz (frame_skip 5), success when info['success'] is set at any step"
  scene_sha256:
    ../.deps/metaworld-3.1.1/assets/sawyer_xyz/sawyer_window_horizontal.xml: b5f6e85b3a73d2418c75fd16a4cf8d760f9fb05f2b6d66117fb1d3e967f24035
    sawyer/metaworld_assets.sha256: dc1cb0be9fe855360280d5a44d4d00d12662fbffe644e55072d2d692d75c6caf
    sawyer/metaworld_ledger/window_close.json: 516dd10958f531339b521df47ef548787a23766338b9af44ea628602be9b3ac9
  parity_test: Tasks/MetaWorldParity.OnTheSameMujocoRsimIsMetaWorldStepForStep
