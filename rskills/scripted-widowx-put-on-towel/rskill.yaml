# rsim's scripted widowx put_on_towel expert packaged as a skill, so that rsim_widowx_put_on_towel is evaluated,
# recorded and gated on a CPU machine like every other suite. Its policy is the registered expert
# named in policy_extras.rsim_policy; expert.yaml is its "weights" (the parameters that identify
# it, hashed into every result's provenance).
schema_version: "0.1"
name: rsim/scripted-widowx-put-on-towel
version: 0.1.0
license: apache-2.0
kind: vla
model_family: act
embodiment_tags: [widowx]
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
  rsim_policy: scripted_put_on_towel
chunk_size: 1
latency_budget:
  per_chunk_ms: 20
description: >-
  rsim's privileged scripted expert for widowx put_on_towel (object poses read from the simulator, IK
  through MuJoCo Jacobians, joint targets through the robot's action groups). A reference for the
  harness, not a learned policy.
actions: [pick, place]
objects: [spoon, towel]
evaluated_tasks: [put_on_towel]
benchmarks:
  rsim_widowx_put_on_towel: 1.0
