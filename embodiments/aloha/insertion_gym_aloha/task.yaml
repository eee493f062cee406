# gym-aloha's AlohaInsertion-v0 (benchmarks.md §1.1) on gym-aloha 0.1.5's own scene, loaded
# unmodified from its wheel and checked against its hashes before each run. Reset, control step,
# reward and success are gym-aloha's (embodiments/aloha/gym_aloha.h), held equal to gym-aloha's own
# episodes by tests/embodiments/gym_aloha_parity_test.cc. 400 steps as lerobot's eval runs it
# (gym-aloha registers 300).
task: insertion_gym_aloha
embodiment: aloha
description: gym-aloha's insertion on its own scene; the right arm's peg goes into the left arm's socket mid-air.
scene: ../../../.deps/gym_aloha-0.1.5/assets/bimanual_viperx_insertion.xml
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
  peg: {size_m: [0.12, 0.02, 0.02], mass_kg: 0.05}
  # four 4 mm walls round a 36 mm square bore, 0.12 m long; the pin (0.08 m, 20 mm square)
  # fills its middle, so the peg touches it 2 cm past the mouth.
  socket: {size_m: [0.12, 0.044, 0.044], pin_length_m: 0.08, mass_kg: 0.05}
