# X-VLA fine-tuned on LIBERO for the Franka Panda, two 224x224 cameras. LeRobot hosts the PyTorch
# checkpoint; rsim keeps its address here and does not run it in-process.
schema_version: "0.1"
name: OpenRAL/rskill-xvla-libero
version: 0.1.0
license: apache-2.0
role: s1
kind: vla
model_family: xvla
embodiment_tags: [franka_panda]
sensors_required:
  - modality: rgb
    vla_feature_key: observation.images.camera1
    min_width: 224
    min_height: 224
  - modality: rgb
    vla_feature_key: observation.images.camera2
    min_width: 224
    min_height: 224
# LIBERO's action: a 6-D end-effector delta (robosuite OSC_POSE, base frame) and a gripper
# command, as action_contract says; franka_panda's cartesian_delta group and its gripper group.
# LIBERO's own gripper runs -1 open .. +1 closed; the schema's gripper conventions have no such
# value, so the manifest names the group's normalized_open_unit (an affine map apart).
actuators_required:
  - kind: cartesian_delta
    n_dof: 6
    control_mode_semantics:
      mode: delta
      reference_frame: base
  - kind: gripper_position
    n_dof: 1
    control_mode_semantics:
      mode: absolute
      gripper_convention: normalized_open_unit
runtime: pytorch
quantization:
  dtype: fp32
  backend: pytorch
weights_uri: hf://lerobot/xvla-libero
source_repo: hf://lerobot/xvla-libero
# Optional for rsim (ADR-0013 §5); the reference requires them for xvla, so they are kept.
processors:
  preprocessor_uri: hf://lerobot/xvla-libero/policy_preprocessor.json
  postprocessor_uri: hf://lerobot/xvla-libero/policy_postprocessor.json
chunk_size: 16
# The reference switches LIBERO's controller to absolute targets for this policy.
sim_env_control_mode: absolute
# A budget, not a measurement.
latency_budget:
  per_chunk_ms: 150
description: >-
  X-VLA fine-tuned on LIBERO for the Franka Panda, two 224x224 cameras, run with the simulator in
  absolute control mode. rsim points at LeRobot's upstream PyTorch weights and does not run them
  in-process.
actions: [pick_and_place, open, close, push, generalist]
scenes: [tabletop, kitchen]
action_contract:
  dim: 7
  representation: delta_ee_6d_plus_gripper
