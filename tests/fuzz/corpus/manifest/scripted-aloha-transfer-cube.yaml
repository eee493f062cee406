# rsim's scripted ALOHA transfer-cube expert packaged as a skill, so that evaluation, write-back,
# gates and nightlies run end to end on a CPU machine. Its policy is the registered expert named
# in policy_extras.rsim_policy; expert.yaml is its "weights" (the parameters that identify it,
# hashed into every result's provenance). model_family is required by the format for vla
# skills; it is act, the family this expert stands in for on this task.
schema_version: "0.1"
name: rsim/scripted-aloha-transfer-cube
version: 0.1.0
license: apache-2.0
kind: vla
model_family: act
embodiment_tags: [aloha]
actuators_required:
  - kind: joint_position
    control_mode_semantics:
      mode: absolute
weights_uri: local://expert.yaml
policy_extras:
  rsim_policy: scripted_transfer_cube
chunk_size: 1
latency_budget:
  per_chunk_ms: 5
description: >-
  rsim's privileged scripted expert for ALOHA transfer-cube (object pose read from the simulator,
  IK through MuJoCo Jacobians, joint targets through the 14-D action group). A reference for the
  harness, not a learned policy.
actions: [transfer, pick, place]
objects: [cube]
evaluated_tasks: [transfer_cube]
benchmarks:
  rsim_aloha_transfer_cube: 1.0
