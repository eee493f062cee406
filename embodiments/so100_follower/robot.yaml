# rsim's SO-100 follower (LeRobot so100_follower; SO-ARM100 arm): one 6-D joint-position action group in
# LeRobot's motor order, shoulder_pan .. wrist_roll then gripper, key `action` (LeRobot's 6-D action). The gripper
# DoF is the jaw joint angle in rad (not normalised; positive opens), like the arm joints. Cameras `top` and
# `wrist` are 256 x 256 at fx = fy = 192 px (rskill-schema.md section 15). See NOTES.md for the model's choices.
schema_version: "0.1"
name: so100_follower
description: SO-ARM100 5-DoF arm with a revolute jaw (LeRobot so100_follower), rsim's own MJCF.
embodiment_kind: manipulator
embodiment_tags: [so100_follower, lerobot]
mjcf: robot.xml
joints:
  - {name: shoulder_pan, type: revolute, role: arm, range: [-1.92, 1.92]}
  - {name: shoulder_lift, type: revolute, role: arm, range: [-3.32, 0.174]}
  - {name: elbow_flex, type: revolute, role: arm, range: [-0.174, 3.14]}
  - {name: wrist_flex, type: revolute, role: arm, range: [-1.66, 1.66]}
  - {name: wrist_roll, type: revolute, role: arm, range: [-2.79, 2.79]}
  - {name: gripper, type: revolute, role: gripper, range: [-0.174, 1.75]}
cameras:
  - {name: top, width: 256, height: 256, fps: 30, vla_feature_key: observation.images.camera1}
  - {name: wrist, width: 256, height: 256, fps: 30, vla_feature_key: observation.images.camera2}
action_groups:
  - group: 1
    control_mode: joint_position
    vla_action_key: action
    n_dof: 6
    dofs:
      - {joint: shoulder_pan, actuator: shoulder_pan}
      - {joint: shoulder_lift, actuator: shoulder_lift}
      - {joint: elbow_flex, actuator: elbow_flex}
      - {joint: wrist_flex, actuator: wrist_flex}
      - {joint: wrist_roll, actuator: wrist_roll}
      - {joint: gripper, actuator: gripper}
state:
  vla_feature_key: observation.state
  group: 1
capabilities:
  has_vision: true
  can_lift_kg: 0.5
