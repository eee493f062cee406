# rsim's own Diffusion Policy for PushT, exported to ONNX and sampled in-process: an observation
# encoder (encoder.onnx: the 96x96 top-down image and the pusher's position -> global_cond) and a
# 1-D conditional UNet denoiser (denoiser.onnx) that rsim's C++ DDIM sampler drives, its schedule
# in the denoiser's metadata (docs/onnx.md, "Diffusion policies"). Trained by
# policies/export/train_diffusion.py on 200 scripted-expert demonstrations (training seeds 0-199;
# rsim_pusht evaluates seeds 1000 and up); provenance.json beside this file has the data digest,
# the configuration and both files' sha256. LeRobot's PyTorch checkpoint for gym-pusht, which
# rsim does not run, is hf://lerobot/diffusion_pusht.
schema_version: "0.1"
name: OpenRAL/rskill-diffusion-pusht
version: 0.2.0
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
runtime: onnx
quantization:
  dtype: fp32
  backend: onnx
weights_uri: local://denoiser.onnx
policy_extras:
  observation_encoder: encoder.onnx
# The denoiser samples a 16-step horizon; the first 8 actions run before the next call.
chunk_size: 16
n_action_steps: 8
# One call: the encoder and ten DDIM steps of the denoiser.
latency_budget:
  per_chunk_ms: 100
paper_url: https://arxiv.org/abs/2303.04137
description: >-
  Diffusion Policy for PushT, trained by rsim on its scripted expert's demonstrations: the 96x96
  top-down image and the pusher's position in, 16-step chunks of absolute pusher targets out. A
  keypoint CNN encoder and a 1-D conditional UNet denoiser; ten DDIM steps sampled in C++ from the
  episode seed. Sized to train on two CPU cores. The actuator is joint_position (2 DoF, absolute),
  not ADR-0013's cartesian_delta.
actions: [push]
objects: [t_block]
scenes: [planar]
evaluated_tasks: [push_t]
state_contract:
  dim: 2  # the pusher's (x, y)
action_contract:
  dim: 2
  representation: joint_positions
benchmarks:
  rsim_pusht: 0.704162
