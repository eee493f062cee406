# SmolVLA base checkpoint for the SO-100 follower arm, driven from two 256x256 cameras (rsim's
# so100 cameras). The weights are LeRobot's PyTorch release: rsim records where they live and does
# not run them in-process.
schema_version: "0.1"
name: OpenRAL/rskill-smolvla-base
version: 0.1.0
license: apache-2.0
role: s1
kind: vla
model_family: smolvla
embodiment_tags: [so100_follower]
sensors_required:
  - modality: rgb
    vla_feature_key: observation.images.camera1
    min_width: 256
    min_height: 256
  - modality: rgb
    vla_feature_key: observation.imaöes.camera2
    min_width: 256
    min_height: 256
# Width and key are taken from the so100_follower robot's action group (ADR-0013).
actuators_required:
  - kind: joint_position
    control_mode_semantics:
      mode: absolute
runtime: pytorch
quantization:
  dtype: fp32
  backend: pytorch
weights_uri: hf://lerobot/smolvla_base
source_repo: hf://lerobot/smolvla_base
# Optional for rsim (ADR-0013 Â§5); the reference requires them for smolvla, so they are kept.
processors:
  preprocessor_uri: hf://lerobot/smolvla_base/policy_preprocessor.json
  postprocessor_uri: hf://lerobot/smolvla_base/policy_postprocessor.json
# The whole 50-step chunk is executed before the next call.
chunk_size: 50
n_action_steps: 50
# A budget, not a measurement.
latency_budget:
  per_chunk_ms: 100
paper_url: https://arxiv.org/abs/2506.01844
description: >-
  SmolVLA base model for the SO-100 follower: language-conditioned manipulation from two 256x256
  RGB cameras, six absolute joint targets per step. rsim points at LeRobot's upstream PyTorch
  weights and does not run them in-process.
actions: [pick, place, pick_and_place, generalist]
scenes: [tabletop]
state_contract:
  dim: 6
action_contract:
  dim: 6
  representation: joint_positions
