# rsim's scripted ur10e push_to_target expert acting through the robot's cartesian_delta group instead of
# joint targets: the same expert, its tool pose turned into the group's end-effector delta, which the group's differential-IK controller turns into joint
# targets. It proves the cartesian path reaches what the joint path reaches
# (rsim_ur10e_push_to_target); see embodiments/ur10e/NOTES.md, "Action modes".
schema_version: "0.1"
name: rsim/scripted-ur10e-push-to-target-cartesian
version: 0.1.0
license: apache-2.0
kind: vla
model_family: act
embodiment_tags: [ur10e]
actuators_required:
  - kind: cartesian_delta
    n_dof: 6
    control_mode_semantics:
      mode: delta
      reference_frame: base
weights_uri: local://expert.yaml
policy_extras:
  rsim_policy: scripted_push_to_target
chunk_size: 1
latency_budget:
  per_chunk_ms: 20
description: >-
  rsim's privileged scripted expert for ur10e push_to_target (object poses read from the
  simulator, end-effector deltas through the robot's cartesian_delta group). A reference for the
  harness, not a learned policy.
actions: [push]
objects: [block]
evaluated_tasks: [push_to_target]
benchmarks:
  rsim_ur10e_push_to_target: 1.0
