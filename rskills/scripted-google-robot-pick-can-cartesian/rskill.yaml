# rsim's scripted google_robot pick_can expert acting through the robot's cartesian_delta group (and
# its gripper group) instead of joint targets: the same expert, its hand pose turned into the
# group's end-effector delta, which the group's differential-IK controller turns into joint
# targets. It proves the cartesian path reaches what the joint path reaches
# (rsim_google_robot_pick_can); see embodiments/google_robot/NOTES.md, "Action modes".
schema_version: "0.1"
name: rsim/scripted-google-robot-pick-can-cartesian
version: 0.1.0
license: apache-2.0
kind: vla
model_family: act
embodiment_tags: [google_robot]
actuators_required:
  - kind: cartesian_delta
    n_dof: 6
    control_mode_semantics:
      mode: delta
      reference_frame: base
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
  rsim's privileged scripted expert for google_robot pick_can (object poses read from the
  simulator, end-effector deltas through the robot's cartesian_delta group). A reference for the
  harness, not a learned policy.
actions: [pick, grasp]
objects: [can]
evaluated_tasks: [pick_can]
benchmarks:
  rsim_google_robot_pick_can: 1.0
