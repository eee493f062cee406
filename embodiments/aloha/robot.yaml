# rsim's ALOHA: two ViperX-300-class arms, one 14-D joint-position action group (ACT/gym-aloha
# layout: left arm 6, left gripper, right arm 6, right gripper). The gripper DoF is normalised
# (0 closed, 1 open) and mapped affinely onto the driven finger's travel, 0.01844 ... 0.058 m;
# the second finger follows through an MJCF equality. See NOTES.md for the model's choices.
schema_version: "0.1"
name: aloha
description: Bimanual ALOHA (two 6-DoF ViperX 300 s arms with parallel grippers), rsim's own MJCF.
embodiment_kind: bimanual
embodiment_tags: [aloha]
mjcf: robot.xml
joints:
  - {name: left/waist, type: revolute, role: arm, range: [-3.14158, 3.14158]}
  - {name: left/shoulder, type: revolute, role: arm, range: [-1.85005, 1.25664]}
  - {name: left/elbow, type: revolute, role: arm, range: [-1.76278, 1.6057]}
  - {name: left/forearm_roll, type: revolute, role: arm, range: [-3.14158, 3.14158]}
  - {name: left/wrist_angle, type: revolute, role: arm, range: [-1.8675, 2.23402]}
  - {name: left/wrist_rotate, type: revolute, role: arm, range: [-3.14158, 3.14158]}
  - {name: left/gripper, mjcf_joint: left/left_finger, type: prismatic, role: gripper, range: [0.021, 0.057]}
  - {name: right/waist, type: revolute, role: arm, range: [-3.14158, 3.14158]}
  - {name: right/shoulder, type: revolute, role: arm, range: [-1.85005, 1.25664]}
  - {name: right/elbow, type: revolute, role: arm, range: [-1.76278, 1.6057]}
  - {name: right/forearm_roll, type: revolute, role: arm, range: [-3.14158, 3.14158]}
  - {name: right/wrist_angle, type: revolute, role: arm, range: [-1.8675, 2.23402]}
  - {name: right/wrist_rotate, type: revolute, role: arm, range: [-3.14158, 3.14158]}
  - {name: right/gripper, mjcf_joint: right/left_finger, type: prismatic, role: gripper, range: [0.021, 0.057]}
cameras:
  - {name: top, width: 640, height: 480, fps: 50, vla_feature_key: observation.images.top}
  - {name: angle, width: 640, height: 480, fps: 50, vla_feature_key: observation.images.angle}
  - {name: left_wrist, width: 640, height: 480, fps: 50, vla_feature_key: observation.images.left_wrist}
  - {name: right_wrist, width: 640, height: 480, fps: 50, vla_feature_key: observation.images.right_wrist}
action_groups:
  - group: 1
    control_mode: joint_position
    vla_action_key: action
    n_dof: 14
    dofs:
      - {joint: left/waist, actuator: left/waist}
      - {joint: left/shoulder, actuator: left/shoulder}
      - {joint: left/elbow, actuator: left/elbow}
      - {joint: left/forearm_roll, actuator: left/forearm_roll}
      - {joint: left/wrist_angle, actuator: left/wrist_angle}
      - {joint: left/wrist_rotate, actuator: left/wrist_rotate}
      - {joint: left/gripper, actuator: left/gripper, scale: 0.03956, offset: 0.01844, gripper_convention: normalized_open_unit}
      - {joint: right/waist, actuator: right/waist}
      - {joint: right/shoulder, actuator: right/shoulder}
      - {joint: right/elbow, actuator: right/elbow}
      - {joint: right/forearm_roll, actuator: right/forearm_roll}
      - {joint: right/wrist_angle, actuator: right/wrist_angle}
      - {joint: right/wrist_rotate, actuator: right/wrist_rotate}
      - {joint: right/gripper, actuator: right/gripper, scale: 0.03956, offset: 0.01844, gripper_convention: normalized_open_unit}
state:
  vla_feature_key: observation.state
  group: 1
capabilities:
  bimanual: true
  has_vision: true
  can_lift_kg: 0.75
