# Meta-World 3.1.1's window-close-v3 (MT10) on its own scene, loaded unmodified from its wheel and
# checked against its hashes before each run. Episode i starts in the state Meta-World's own reset
# left for MT10(seed=1000)'s variation i (the ledger, written by
# scripts/peers/make_metaworld_ledger.py), including the model fields that reset writes (body
# window's position and the goal marker's), applied to each worker's own model; the step,
# observation and success are Meta-World's (embodiments/sawyer/metaworld.h), replayed against its
# own episodes by tests/embodiments/metaworld_parity_test.cc. 500 steps (max_path_length).
task: window_close_metaworld
embodiment: sawyer
description: Meta-World's window-close-v3 on its own scene; the hand slides the window shut by its handle.
scene: ../../../.deps/metaworld-3.1.1/assets/sawyer_xyz/sawyer_window_horizontal.xml
robot: ../metaworld_robot.yaml
reference_scene:
  package: metaworld
  version: 3.1.1
  root: ../../../.deps/metaworld-3.1.1
  hashes: ../metaworld_assets.sha256
  fetch: bash scripts/fetch_metaworld.sh
ledger: ../metaworld_ledger/window_close.json
# reset_mocap_welds: the hand's weld at zero offset with torque scale 5, before any episode.
model_writes:
  eq_data: {"0": [0, 0, 0, 0, 0, 0, -1, 0, 0, 0, 5]}
control_hz: 80          # 5 physics steps of 0.0025 s (Meta-World's frame_skip)
episode_steps: 500
