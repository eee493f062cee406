# rsim's scripted experts for Meta-World's tasks packaged as a skill, so the metaworld_* suites
# are evaluated, recorded and gated on a CPU machine. Its policy is each task's registered expert
# (policy_extras.rsim_policy: scripted), which follows the strategy of Meta-World's own scripted
# policy for that task; it acts through Meta-World's 4-D action (metaworld_robot.yaml).
schema_version: "0.1"
name: rsim/scripted-sawyer-metaworld
version: 0.1.0
license: apache-2.0
kind: vla
model_family: act
embodiment_tags: [sawyer]
actuators_required:
  - kind: cartesian_delta
    n_dof: 3
    control_mode_semantics:
      mode: delta
      reference_frame: world
  - kind: gripper_position
    n_dof: 1
    control_mode_semantics:
      mode: absolute
      gripper_convention: normalized_open_symmetric
weights_uri: local://expert.yaml
policy_extras:
  rsim_policy: scripted
chunk_size: 1
latency_budget:
  per_chunk_ms: 20
description: >-
  rsim's privileged scripted experts for Meta-World's tasks (the hand, object and goal read from
  the simulator and the episode's ledger entry, Meta-World's policies' waypoints and gains), through
  Meta-World's xyz-delta-and-grip action. A reference for the harness, not a learned policy.
actions: [reach, push, pick_and_place, open, close, insert, slide]
objects: [puck, door, drawer, button, peg, window]
evaluated_tasks: [reach_metaworld, push_metaworld, pick_place_metaworld, door_open_metaworld,
                  drawer_open_metaworld, drawer_close_metaworld, button_press_topdown_metaworld,
                  peg_insert_side_metaworld, window_open_metaworld, window_close_metaworld]
benchmarks:
  metaworld_button_press_topdown: 1.0
  metaworld_door_open: 0.96
  metaworld_drawer_close: 1.0
  metaworld_drawer_open: 1.0
  metaworld_mt10: 0.98
  metaworld_peg_insert_side: 0.84
  metaworld_pick_place: 1.0
  metaworld_push: 1.0
  metaworld_reach: 1.0
  metaworld_window_close: 1.0
  metaworld_window_open: 1.0
