# pi0.5 fine-tuned on LIBERO for the Franka Panda, stored 4-bit (NF4) to fit small GPUs. The
# weights are a PyTorch checkpoint on the Hub; rsim names them here and does not run them
# in-process.
schema_version: "0.1"
name: OpenRAL/rskill-pi05-libero-nf4
version: 0.1.0
license: permissive_research
role: s1
kind: vla
model_family: pi05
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
# NF4 has no dtype of its own in the schema; int4 is the nearest.
quantization:
  dtype: int4
  backend: pytorch
weights_uri: hf://OpenRAL/rskill-pi05-libero-nf4
source_repo: hf://OpenRAL/rskill-pi05-libero-nf4
# Optional for rsim (ADR-0013 §5); the reference requires them for pi05, so they are kept.
processors:
  preprocessor_uri: hf://OpenRAL/rskill-pi05-libero-nf4/policy_preprocessor.json
  postprocessor_uri: hf://OpenRAL/rskill-pi05-libero-nf4/policy_postprocessor.json
# A 50-step chunk of which the first 25 are executed.
chunk_size: 50
n_action_steps: 25
# Budgets, not measurements.
latency_budget:
  per_chunk_ms: 250
min_vram_gb:
  int4: 6.0
paper_url: https://arxiv.org/abs/2504.16054
description: >-
  pi0.5 fine-tuned on LIBERO for the Franka Panda, NF4-quantised (declared int4), two 224x224
  cameras; emits a 6-D end-effector delta plus gripper per step. rsim points at the upstream
  PyTorch weights and does not run them in-process.
actions: [pick_and_place, open, close, push, generalist]
scenes: [tabletop, kitchen]
action_contract:
  dim: 7
  representation: delta_ee_6d_plus_gripper
