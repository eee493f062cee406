# ACT on rsim's ALOHA insertion task (one arm holds the socket, the other brings the peg in). The
# weights are LeRobot's PyTorch checkpoint, named here only as a pointer: rsim does not load them.
# Until an in-tree ONNX policy exists, run the suite with `--policy scripted`.
schema_version: "0.1"
name: OpenRAL/rskill-act-aloha-insertion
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
# One bimanual joint-position group; its width (14) and key come from the aloha robot (ADR-0013).
actuators_required:
  - kind: joint_position
    control_mode_semantics:
      mode: absolute
runtime: pytorch
quantization:
  dtype: fp32
  backend: pytorch
weights_uri: hf://lerobot/act_aloha_sim_insertion_human
source_repo: hf://lerobot/act_aloha_sim_insertion_human
# Same policy shape as act-aloha: a 100-step chunk, re-inferred every step with temporal
# ensembling, hence no n_action_steps.
chunk_size: 100
latency_budget:
  per_chunk_ms: 25
paper_url: https://arxiv.org/abs/2304.13705
description: >-
  ACT (Action Chunking with Transformers) for ALOHA bimanual peg-in-socket insertion. rsim points at
  LeRobot's upstream PyTorch checkpoint and does not run it in-process; use --policy scripted on
  the insertion suite until an in-tree ONNX export lands.
actions: [insert, pick]
objects: [peg, socket]
scenes: [tabletop]
evaluated_tasks: [insertion]
state_contract:
  dim: 14
action_contract:
  dim: 14
  representation: joint_positions
