# rsim's UR10e: a 6-DoF arm with a flat pusher on its flange (no gripper), one 6-D joint-position action
# group (Menagerie's joint and actuator names; radians, scale 1). See NOTES.md for the model's choices.
# Group 3 is a second mode: cartesian_delta 6 (robosuite's OSC_POSE convention) over the same 6
# joints, through a differential-IK controller (NOTES.md, "Action modes"). A skill binds one of
# the two; binding both is refused.
schema_version: "0.1"
name: ur10e
description: Universal Robots UR10e 6-DoF arm with a fixed flat pusher tool, rsim's own MJCF.
embodiment_kind: manipulator
embodiment_tags: [ur10e]
mjcf: robot.xml
joints:
  - {name: shoulder_pan_joint, type: revolute, role: arm, range: [-6.28319, 6.28319]}
  - {name: shoulder_lift_joint, type: revolute, role: arm, range: [-6.28319, 6.28319]}
  - {name: elbow_joint, type: revolute, role: arm, range: [-3.1415, 3.1415]}
  - {name: wrist_1_joint, type: revolute, role: arm, range: [-6.28319, 6.28319]}
  - {name: wrist_2_joint, type: revolute, role: arm, range: [-6.28319, 6.28319]}
  - {name: wrist_3_joint, type: revolute, role: arm, range: [-6.28319, 6.28319]}
cameras:
  - {name: front, width: 256, height: 256, fps: 20, vla_feature_key: observation.images.camera1}
  - {name: top, width: 256, height: 256, fps: 20, vla_feature_key: observation.images.camera2}
action_groups:
  - group: 1
    control_mode: joint_position
    vla_action_key: action
    n_dof: 6
    dofs:
      - {joint: shoulder_pan_joint, actuator: shoulder_pan}
      - {joint: shoulder_lift_joint, actuator: shoulder_lift}
      - {joint: elbow_joint, actuator: elbow}
      - {joint: wrist_1_joint, actuator: wrist_1}
      - {joint: wrist_2_joint, actuator: wrist_2}
      - {joint: wrist_3_joint, actuator: wrist_3}
  - group: 3
    control_mode: cartesian_delta
    vla_action_key: action
    n_dof: 6
    controller:
      drives_group: 1
      site: pusher
      frame: base
      frame_body: base
      rotation: axis_angle
      position_scale: 0.05
      rotation_scale: 0.5
      action_clip: 1.0
      max_joint_step: 0.2
      gravity_feedforward: true
      convention: "robosuite's OSC_POSE delta: actions in [-1, 1], 0.05 m and 0.5 rad per unit, axis-angle, base frame"
state:
  vla_feature_key: observation.state
  group: 1
capabilities:
  has_vision: true
