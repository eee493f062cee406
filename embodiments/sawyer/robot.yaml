# rsim's Rethink Sawyer: one 7-DoF joint-position group (group 1, key `action`). The hand is a
# fixed pusher (no gripper, as in Menagerie's Sawyer), so there is no gripper group. See
# NOTES.md for the model's choices.
# Group 3 is a second mode: cartesian_delta 6 (robosuite's OSC_POSE convention) over the same 7
# joints, through a differential-IK controller (NOTES.md, "Action modes"). A skill binds one of
# the two; binding both is refused.
schema_version: "0.1"
name: sawyer
description: Rethink Sawyer (7-DoF arm with a fixed pusher hand), rsim's own MJCF.
embodiment_kind: manipulator
embodiment_tags: [sawyer]
mjcf: robot.xml
joints:
  - {name: right_j0, type: revolute, role: arm, range: [-3.0503, 3.0503]}
  - {name: right_j1, type: revolute, role: arm, range: [-3.8095, 2.2736]}
  - {name: right_j2, type: revolute, role: arm, range: [-3.0426, 3.0426]}
  - {name: right_j3, type: revolute, role: arm, range: [-3.0439, 3.0439]}
  - {name: right_j4, type: revolute, role: arm, range: [-2.9761, 2.9761]}
  - {name: right_j5, type: revolute, role: arm, range: [-2.9761, 2.9761]}
  - {name: right_j6, type: revolute, role: arm, range: [-4.7124, 4.7124]}
cameras:
  - {name: corner2, width: 480, height: 480, fps: 80, vla_feature_key: observation.images.camera1}
  - {name: topview, width: 480, height: 480, fps: 80, vla_feature_key: observation.images.topview}
action_groups:
  - group: 1
    control_mode: joint_position
    vla_action_key: action
    n_dof: 7
    dofs:
      - {joint: right_j0, actuator: a0}
      - {joint: right_j1, actuator: a1}
      - {joint: right_j2, actuator: a2}
      - {joint: right_j3, actuator: a3}
      - {joint: right_j4, actuator: a4}
      - {joint: right_j5, actuator: a5}
      - {joint: right_j6, actuator: a6}
  - group: 3
    control_mode: cartesian_delta
    vla_action_key: action
    n_dof: 6
    controller:
      drives_group: 1
      site: tcp
      frame: base
      frame_body: base
      rotation: axis_angle
      position_scale: 0.05
      rotation_scale: 0.5
      action_clip: 1.0
      max_joint_step: 0.2
      nullspace_gain: 0.05
      posture: [0, -1.18, 0, 2.18, 0, 0.57, 3.3161]
      convention: "robosuite's OSC_POSE delta: actions in [-1, 1], 0.05 m and 0.5 rad per unit, axis-angle, base frame (Meta-World's mocap hand is its own scene)"
state:
  vla_feature_key: observation.state
  group: 1
capabilities:
  has_vision: true
