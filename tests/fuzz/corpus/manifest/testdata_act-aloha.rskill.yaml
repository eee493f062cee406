# rSkill manifest: ACT on ALOHA, bimanual transfer-cube (gym-aloha sim).
# Written in OpenRAL's V1 layout; rsim keeps it as a fixture to check it still reads that layout.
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

# ADR-0013: n_dof and vla_action_key are left out; the loader fills them from the
# aloha robot's action spec.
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

# No processors block on purpose: this checkpoint predates PolicyProcessorPipeline and keeps its
# normalisation stats inside model.safetensors. The ACT adapter falls back when processors is None.

# ACT's default: re-infer every step and blend the overlapping chunks (temporal ensembling),
# so n_action_steps is not set.
chunk_size: 100

# Warm full-chunk inference measured at 16 ms (about 12 ms in bf16) on an RTX 4070 Laptop GPU.
# 25 ms here; with the latency tests' 100 % tolerance that is a 50 ms ceiling.
latency_budget:
  per_chunk_ms: 25

# Success rate over 50 episodes.
benchmarks:
  aloha_transfer_cube: 0.82

paper_url: https://arxiv.org/abs/2304.13705
description: >-
  ACT (Action Chunking with Transformers) trained on human demonstrations of the ALOHA
  bimanual transfer-cube task: the right arm picks the cube and hands it to the left arm.
evaluated_tasks: [aloha_transfer_cube]
actions: [transfer, pick, place]
objects: [cube]
scenes: [tabletop]

# 2 arms x (6 arm joints + 1 gripper).
action_contract:
  dim: 14
  representation: joint_positions
state_contract:
  dim: 14
