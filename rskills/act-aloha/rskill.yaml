# rsim's own ACT-style policy for its ALOHA transfer-cube task, exported to ONNX and run in-process
# by rsim's executor (docs/onnx.md). Trained by policies/export/train_act.py on 100 scripted-expert
# demonstrations (training seeds 0-99; rsim's suites evaluate seeds 1000 and up) rendered at
# 128x96 from the top camera; provenance.json beside this file has the data digest, the
# configuration and the checkpoint. LeRobot's PyTorch checkpoint for the same task, which rsim
# does not run, is hf://lerobot/act_aloha_sim_transfer_cube_human.
schema_version: "0.1"
name: OpenRAL/rskill-act-aloha
version: 0.2.0
license: mit
role: s1
kind: vla
model_family: act
embodiment_tags: [aloha]
# The model takes the top camera at 128x96 (its input is [batch, 3, 96, 128]); rsim renders it so.
sensors_required:
  - modality: rgb
    vla_feature_key: observation.images.top
    min_width: 128
    min_height: 96
# n_dof (14) and vla_action_key are filled from the aloha robot's action group (ADR-0013).
actuators_required:
  - kind: joint_position
    control_mode_semantics:
      mode: absolute
runtime: onnx
quantization:
  dtype: fp32
  backend: onnx
weights_uri: local://act.onnx
# ACT re-infers every step and blends the overlapping chunks (temporal ensembling, weights
# exp(-0.01 i), oldest first), so no n_action_steps here.
chunk_size: 50
policy_extras:
  temporal_ensemble_coeff: 0.01
latency_budget:
  per_chunk_ms: 25
paper_url: https://arxiv.org/abs/2304.13705
description: >-
  ACT-style policy (action chunking with transformers) for ALOHA bimanual cube transfer, trained
  by rsim on its scripted expert's demonstrations: top camera at 128x96 and the 14-D joint state
  in, 50-step chunks of 14-D joint targets out, blended by temporal ensembling. A small model
  (0.8 M parameters, no CVAE; spatial-softmax keypoints and a grasp-plan head find the cube) sized
  to train on two CPU cores. 50/50 on rsim_aloha_transfer_cube.
actions: [transfer, pick, place]
objects: [cube]
scenes: [tabletop]
evaluated_tasks: [transfer_cube]
state_contract:
  dim: 14
action_contract:
  dim: 14
  representation: joint_positions
benchmarks:
  rsim_aloha_transfer_cube: 1.0
