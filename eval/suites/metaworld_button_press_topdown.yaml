# Meta-World 3.1.1's button-press-topdown-v3, one of MT10's ten tasks, on Meta-World's own scene (loaded from its
# wheel, unmodified and hash-checked), under its benchmark's name. Episode i starts where
# Meta-World's own reset left MT10(seed=1000)'s variation i (the ledger, whose sha256 is pinned
# below and recorded with every result); the step, observation and success are Meta-World's, held
# to its own episodes by the parity test below. 500 steps (max_path_length), success at any step.
id: metaworld_button_press_topdown
description: The hand presses the button down from above (Meta-World's button-press-topdown-v3 on its own scene).
embodiment: sawyer
tasks: [button_press_topdown_metaworld]
episodes: 50
base_seed: 1000
max_steps: 500
reference:
  benchmark: Meta-World MT10 button-press-topdown-v3
  package: metaworld
  version: 3.1.1
  protocol: "metaworld.MT10(seed=1000): episode i on variation i of the task's 50 (seed 1000 + i names the ledger entry), 500 control steps at 80 Hz (frame_skip 5), success when info['success'] is set at any step"
  scene_sha256:
    ../.deps/metaworld-3.1.1/assets/sawyer_xyz/sawyer_button_press_topdown.xml: 40a5fd5df87fc759259ac166906795288b33a3529f14f11812d8b75fe346f958
    sawyer/metaworld_assets.sha256: dc1cb0be9fe855360280d5a44d4d00d12662fbffe644e55072d2d692d75c6caf
    sawyer/metaworld_ledger/button_press_topdown.json: 257572e2d64abffb06d3362dd8f3e4acc82df73e174168ec5871d3af362241b5
  parity_test: Tasks/MetaWorldParity.OnTheSameMujocoRsimIsMetaWorldStepForStep
