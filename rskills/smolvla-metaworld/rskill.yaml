# SmolVLA fine-tuned on Meta-World for the Sawyer arm, one 224x224 camera. LeRobot's PyTorch
# checkpoint is kept here as a pointer; rsim does not run it in-process.
schema_version: "0.1"
name: OpenRAL/rskill-smolvla-metaworld
version: 0.1.0
license: apache-2.0
role: s1
kind: vla
model_family: smolvla
embodiment_tags: [sawyer]
sensors_required:
  - modality: rgb
    vla_feature_key: observation.images.camera1
    min_width: 224
    min_height: 224
# Meta-World's action, which the checkpoint emits: an xyz delta of the hand through the mocap
# weld (float32, times 1/100 m) and a grip effort, -1 open .. +1 closed (4-D). It binds
# embodiments/sawyer/metaworld_robot.yaml, the Sawyer of Meta-World's own scenes; rsim's own
# joint-position Sawyer has no such group.
actuators_required:
  - kind: cartesian_delta
    n_dof: 3
    control_mode_semantics:
      mode: delta
      reference_frame: world
  - kind: gripper_position
    n_dof: 1
    control_mode_semantics:
      mode: absolute
      gripper_convention: normalized_open_symmetric
runtime: pytorch
quantization:
  dtype: fp32
  backend: pytorch
weights_uri: hf://lerobot/smolvla_metaworld
source_repo: hf://lerobot/smolvla_metaworld
# Optional for rsim (ADR-0013 §5); the reference requires them for smolvla, so they are kept.
processors:
  preprocessor_uri: hf://lerobot/smolvla_metaworld/policy_preprocessor.json
  postprocessor_uri: hf://lerobot/smolvla_metaworld/policy_postprocessor.json
chunk_size: 16
# A budget, not a measurement.
latency_budget:
  per_chunk_ms: 100
paper_url: https://arxiv.org/abs/2506.01844
description: >-
  SmolVLA fine-tuned on Meta-World for the Sawyer arm, one 224x224 camera; emits a 3-D end-effector
  delta plus gripper (Meta-World's 4-D action). rsim points at LeRobot's upstream PyTorch weights
  and does not run them in-process.
actions: [pick_and_place, push, open, close, generalist]
scenes: [tabletop]
# The Meta-World tasks rsim runs on Meta-World's own scenes (its other MT10 tasks are not in rsim
# yet); the gate checks the skill against their robot file.
evaluated_tasks: [reach_metaworld, push_metaworld, pick_place_metaworld]
# The checkpoint's 4-D action, as actuators_required above binds it (3 + 1).
action_contract:
  dim: 4
  representation: delta_ee_3d_plus_gripper
