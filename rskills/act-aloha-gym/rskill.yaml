# rsim's ACT-style policy (the model of act-aloha, docs/onnx.md) trained on gym-aloha's own scene:
# 100 scripted-expert demonstrations on task transfer_cube_gym_aloha (training seeds 0-99; the
# suites evaluate seeds 1000 and up), the top camera rendered at 128x96 as the reference suite
# renders it (4x MSAA, shadows: rsim collect --shadows --msaa 4). Its suite is aloha_transfer_cube,
# gym-aloha's benchmark as lerobot-eval runs it. act-aloha stays the model of rsim's own scene;
# provenance.json beside this file has the data digest, the configuration and the checkpoint.
schema_version: "0.1"
name: rsim/act-aloha-gym
version: 0.1.0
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
# n_dof (14) and vla_action_key are filled from the robot's action group (ADR-0013).
actuators_required:
  - kind: joint_position
    control_mode_semantics:
      mode: absolute
runtime: onnx
quantization:
  dtype: fp32
  backend: onnx
weights_uri: local://act.onnx
# Re-inferred every step, the overlapping chunks blended (temporal ensembling, exp(-0.01 i)).
chunk_size: 50
policy_extras:
  temporal_ensemble_coeff: 0.01
latency_budget:
  per_chunk_ms: 25
paper_url: https://arxiv.org/abs/2304.13705
description: >-
  ACT-style policy for gym-aloha's transfer cube on gym-aloha's own scene (AlohaTransferCube-v0),
  trained by rsim on its scripted expert's demonstrations there: top camera at 128x96 and the
  14-D joint state in, 50-step chunks of 14-D joint targets out, blended by temporal ensembling.
  The act-aloha model (0.8 M parameters), retrained on the reference benchmark's scene.
actions: [transfer, pick, place]
objects: [cube]
scenes: [tabletop]
evaluated_tasks: [transfer_cube_gym_aloha]
state_contract:
  dim: 14
action_contract:
  dim: 14
  representation: joint_positions
benchmarks:
  aloha_transfer_cube: 0.98
