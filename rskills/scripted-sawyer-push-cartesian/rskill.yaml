# rsim's scripted sawyer push expert acting through the robot's cartesian_delta group instead of
# joint targets: the same expert, its tool pose turned into the group's end-effector delta, which the group's differential-IK controller turns into joint
# targets. It proves the cartesian path reaches what the joint path reaches
# (rsim_sawyer_push); see embodiments/sawyer/NOTES.md, "Action modes".
schema_version: "0.1"
name: rsim/scripted-sawyer-push-cartesian
version: 0.1.0
license: apache-2.0
kind: vla
model_family: act
embodiment_tags: [sawyer]
actuators_required:
  - kind: cartesian_delta
    n_dof: 6
    control_mode_semantics:
      mode: delta
      reference_frame: base
weights_uri: local://expert.yaml
policy_extras:
  rsim_policy: scripted_push
chunk_size: 1
latency_budget:
  per_chunk_ms: 20
description: >-
  rsim's privileged scripted expert for sawyer push (object poses read from the
  simulator, end-effector deltas through the robot's cartesian_delta group). A reference for the
  harness, not a learned policy.
actions: [push]
objects: [puck]
evaluated_tasks: [push]
benchmarks:
  rsim_sawyer_push: 1.0
