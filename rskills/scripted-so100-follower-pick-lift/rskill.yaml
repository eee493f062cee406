# rsim's scripted so100_follower pick_lift expert packaged as a skill, so that rsim_so100_follower_pick_lift is evaluated,
# recorded and gated on a CPU machine like every other suite. Its policy is the registered expert
# named in policy_extras.rsim_policy; expert.yaml is its "weights" (the parameters that identify
# it, hashed into every result's provenance).
schema_version: "0.1"
name: rsim/scripted-so100-follower-pick-lift
version: 0.1.0
license: apache-2.0
kind: vla
model_family: act
embodiment_tags: [so100_follower]
actuators_required:
  - kind: joint_position
    control_mode_semantics:
      mode: absolute
weights_uri: local://expert.yaml
policy_extras:
  rsim_policy: scripted_pick_lift
chunk_size: 1
latency_budget:
  per_chunk_ms: 20
description: >-
  rsim's privileged scripted expert for so100_follower pick_lift (object poses read from the simulator, IK
  through MuJoCo Jacobians, joint targets through the robot's action groups). A reference for the
  harness, not a learned policy.
actions: [pick, grasp]
objects: [cube]
evaluated_tasks: [pick_lift]
benchmarks:
  rsim_so100_follower_pick_lift: 1.0
