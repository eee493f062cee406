# rsim's scripted ur5e push_to_target expert packaged as a skill, so that rsim_ur5e_push_to_target is evaluated,
# recorded and gated on a CPU machine like every other suite. Its policy is the registered expert
# named in policy_extras.rsim_policy; expert.yaml is its "weights" (the parameters that identify
# it, hashed into every result's provenance).
schema_version: "0.1"
name: rsim/scripted-ur5e-push-to-target
version: 0.1.0
license: apache-2.0
kind: vla
model_family: act
embodiment_tags: [ur5e]
actuators_required:
  - kind: joint_position
    control_mode_semantics:
      mode: absolute
weights_uri: local://expert.yaml
policy_extras:
  rsim_policy: scripted_push_to_target
chunk_size: 1
latency_budget:
  per_chunk_ms: 20
description: >-
  rsim's privileged scripted expert for ur5e push_to_target (object poses read from the simulator, IK
  through MuJoCo Jacobians, joint targets through the robot's action groups). A reference for the
  harness, not a learned policy.
actions: [push]
objects: [block]
evaluated_tasks: [push_to_target]
benchmarks:
  rsim_ur5e_push_to_target: 1.0
