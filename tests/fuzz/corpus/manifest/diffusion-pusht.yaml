# Diffusion Policy on PushT: a 2-D pusher shoves a T block onto a target pose, seen from one
# 96x96 top-down image. rsim keeps the upstream LeRobot PyTorch checkpoint as a pointer only and
# does not run it in-process.
schema_version: "0.1"
name: OpenRAL/rskill-diffusion-pusht
version: 0.1.0
license: apache-2.0
role: s1
kind: vla
model_family: diffusion
embodiment_tags: [pusht]
sensors_required:
  - modality: rgb
    vla_feature_key: observation.image
    min_width: 96
    min_height: 96
# Deliberate departure from ADR-0013's table, which lists cartesian_delta here: a PushT action is
# the absolute (x, y) target of the pusher, so rsim declares an absolute joint_position actuator
# over the pusher's two slide joints. The reference's later code made the same correction.
actuators_required:
  - kind: joint_position
    n_dof: 2
    control_mode_semantics:
      mode: absolute
runtime: pytorch
quantization:
  dtype: fp32
  backend: pytorch
weights_uri: hf://lerobot/diffusion_pusht
source_repo: hf://lerobot/diffusion_pusht
# rsim does not need these (processors are optional here, ADR-0013 §5), but the reference refuses
# a diffusion manifest without them, so they stay to keep the file loadable there.
processors:
  preprocessor_uri: hf://lerobot/diffusion_pusht/policy_preprocessor.json
  postprocessor_uri: hf://lerobot/diffusion_pusht/policy_postprocessor.json
# The denoiser predicts a 16-step horizon; only the first 8 actions are executed before the
# next call.
chunk_size: 16
n_action_steps: 8
# A budget for one full denoising pass, not a number rsim has measured.
latency_budget:
  per_chunk_ms: 250
paper_url: https://arxiv.org/abs/2303.04137
description: >-
  Diffusion Policy for PushT: push the T block onto its goal pose from one 96x96 top-down image.
  rsim points at LeRobot's upstream PyTorch weights and does not run them in-process. The action
  is an absolute 2-D pusher target, so the actuator is joint_position (2 DoF, absolute) rather than
  the cartesian_delta that ADR-0013's table lists.
actions: [push]
objects: [t_block]
scenes: [planar]
state_contract:
  dim: 2  # the pusher's (x, y)
action_contract:
  dim: 2
  representation: joint_positions
