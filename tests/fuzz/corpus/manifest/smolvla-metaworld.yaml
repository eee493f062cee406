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
# ADR-0013's table: joint_position, width and key from the sawyer robot file. The action_contract
# below is an end-effector xyz delta plus gripper; reconciling the two is the ADR-0036 follow-up.
actuators_required:
  - kind: joint_position
    control_mode_semantics:
      mode: absolute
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
# No action_contract: the upstream checkpoint emits Meta-World's 4-D action (end-effector xyz
# delta via mocap, plus gripper), which rsim's joint-position Sawyer does not execute. The ADR's
# joint_position declaration above stands (7 DoF, auto-filled from the sawyer robot file); the
# former `action_contract: {dim: 4, representation: delta_ee_3d_plus_gripper}` contradicted it.
