# rsim's scripted franka_panda pick_place expert packaged as a skill, so that rsim_franka_panda_pick_place is evaluated,
# recorded and gated on a CPU machine like every other suite. Its policy is the registered expert
# named in policy_extras.rsim_policy; expert.yaml is its "weights" (the parameters that identify
# it, hashed into every result's provenance).
schema_version: "0.1"
name: rsim/scripted-franka-panda-pick-place
version: 0.1.0
license: apache-2.0
kind: vla
model_family: act
embodiment_tags: [franka_panda]
actuators_required:
  - kind: joint_position
    control_mode_semantics:
      mode: absolute
  - kind: gripper_position
    control_mode_semantics:
      mode: absolute
      gripper_convention: normalized_open_unit
weights_uri: local://expert.yaml
policy_extras:
  rsim_policy: scripted_pick_place
chunk_size: 1
latency_budget:
  per_chunk_ms: 20
description: >-
  rsim's privileged scripted expert for franka_panda pick_place (object poses read from the simulator, IK
  through MuJoCo Jacobians, joint targets through the robot's action groups). A reference for the
  harness, not a learned policy.
actions: [pick, place, pick_and_place]
objects: [cube, basket]
evaluated_tasks: [pick_place]
benchmarks:
  rsim_franka_panda_pick_place: 1.0
