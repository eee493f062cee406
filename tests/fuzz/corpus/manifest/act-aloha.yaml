# ACT on rsim's ALOHA transfer-cube task. rsim cannot run the upstream PyTorch checkpoint: the
# weights below are LeRobot's, kept here as a pointer. The in-tree ONNX policy replaces them once
# it is trained (see the ONNX issue); until then `rsim run --skill act-aloha --policy scripted`.
schema_version: "0.1"
name: OpenRAL/rskill-act-aloha
version: 0.1.0
license: mit
role: s1
kind: vla
model_family: act
embodiment_tags: [aloha]
sensors_required:
  - modality: rgb
    vla_feature_key: observation.images.top
    min_width: 640
    min_height: 480
# n_dof (14) and vla_action_key are filled from the aloha robot's action group (ADR-0013).
actuators_required:
  - kind: joint_position
    control_mode_semantics:
      mode: absolute
runtime: pytorch
quantization:
  dtype: fp32
  backend: pytorch
weights_uri: hf://lerobot/act_aloha_sim_transfer_cube_human
source_repo: hf://lerobot/act_aloha_sim_transfer_cube_human
# ACT re-infers every step and blends overlapping chunks (temporal ensembling), so no
# n_action_steps here.
chunk_size: 100
latency_budget:
  per_chunk_ms: 25
paper_url: https://arxiv.org/abs/2304.13705
description: >-
  ACT (Action Chunking with Transformers) for ALOHA bimanual cube transfer. Points at LeRobot's
  PyTorch checkpoint, which rsim does not run in-process; run it with --policy scripted until the
  in-tree ONNX export lands.
actions: [transfer, pick, place]
objects: [cube]
scenes: [tabletop]
evaluated_tasks: [transfer_cube]
state_contract:
  dim: 14
action_contract:
  dim: 14
  representation: joint_positions
