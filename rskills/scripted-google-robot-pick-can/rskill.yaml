# rsim's scripted google_robot pick_can expert packaged as a skill, so that rsim_google_robot_pick_can is evaluated,
# recorded and gated on a CPU machine like every other suite. Its policy is the registered expert
# named in policy_extras.rsim_policy; expert.yaml is its "weights" (the parameters that identify
# it, hashed into every result's provenance).
schema_version: "0.1"
name: rsim/scripted-google-robot-pick-can
version: 0.1.0
license: apache-2.0
kind: vla
model_family: act
embodiment_tags: [google_robot]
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
  rsim_policy: scripted_pick_can
chunk_size: 1
latency_budget:
  per_chunk_ms: 20
description: >-
  rsim's privileged scripted expert for google_robot pick_can (object poses read from the simulator, IK
  through MuJoCo Jacobians, joint targets through the robot's action groups). A reference for the
  harness, not a learned policy.
actions: [pick, grasp]
objects: [can]
evaluated_tasks: [pick_can]
benchmarks:
  rsim_google_robot_pick_can: 1.0
