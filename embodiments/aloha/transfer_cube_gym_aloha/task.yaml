# gym-aloha's AlohaTransferCube-v0 (benchmarks.md §1.1) on gym-aloha 0.1.5's own scene, loaded
# unmodified from its wheel and checked against its hashes before each run. Reset, control step,
# reward and success are gym-aloha's (embodiments/aloha/gym_aloha.h), held equal to gym-aloha's own
# episodes by tests/embodiments/gym_aloha_parity_test.cc. 400 steps as lerobot's eval runs it
# (gym-aloha registers 300).
task: transfer_cube_gym_aloha
embodiment: aloha
description: gym-aloha's transfer cube on its own scene; the right arm hands the red box to the left.
scene: ../../../.deps/gym_aloha-0.1.5/assets/bimanual_viperx_transfer_cube.xml
robot: ../gym_aloha_robot.yaml
reference_scene:
  package: gym-aloha
  version: 0.1.5
  root: ../../../.deps/gym_aloha-0.1.5
  hashes: ../gym_aloha_assets.sha256
  fetch: bash scripts/fetch_gym_aloha.sh
control_hz: 50          # 10 physics steps of 0.002 s, dm_control's legacy step
episode_steps: 400
objects:
  box: {size_m: [0.04, 0.04, 0.04], mass_kg: 0.05}
