# gym-aloha 0.1.5's bimanual ViperX scene (bimanual_viperx_transfer_cube.xml, as its wheel ships
# it; scripts/fetch_gym_aloha.sh unpacks it under .deps/) described as a robot file: the robot of
# the tasks transfer_cube_gym_aloha and insertion_gym_aloha (their task.yaml `robot`). Its 16
# actuators have no names and no MJCF groups, and each gripper is two finger actuators driven +g
# and -g. So the DoFs bind actuators by the joint they drive, the second finger mirrors the first,
# the file assigns the group, and the 14-D action is mapped in float32 as gym-aloha maps its
# float32 action under NumPy 2 (unnormalize_puppet_gripper_position: g * (0.058 - 0.01844) +
# 0.01844). No `mjcf`: the scenes are the tasks' (task.yaml `scene`, outside this folder).
# tests/eval/check_command_test.cc also checks it as a user would, beside the unpacked scene.
schema_version: "0.1"
name: aloha_gym
description: gym-aloha's bimanual ViperX 300 s (two 6-DoF arms, two-finger grippers), as its wheel ships it.
embodiment_kind: bimanual
embodiment_tags: [aloha]
actuator_groups: robot_file
joints:
  - {name: left/waist, mjcf_joint: vx300s_left/waist, type: revolute, role: arm, range: [-3.14158, 3.14158]}
  - {name: left/shoulder, mjcf_joint: vx300s_left/shoulder, type: revolute, role: arm, range: [-1.85005, 1.25664]}
  - {name: left/elbow, mjcf_joint: vx300s_left/elbow, type: revolute, role: arm, range: [-1.76278, 1.6057]}
  - {name: left/forearm_roll, mjcf_joint: vx300s_left/forearm_roll, type: revolute, role: arm, range: [-3.14158, 3.14158]}
  - {name: left/wrist_angle, mjcf_joint: vx300s_left/wrist_angle, type: revolute, role: arm, range: [-1.8675, 2.23402]}
  - {name: left/wrist_rotate, mjcf_joint: vx300s_left/wrist_rotate, type: revolute, role: arm, range: [-3.14158, 3.14158]}
  - {name: left/gripper, mjcf_joint: vx300s_left/left_finger, type: prismatic, role: gripper, range: [0.021, 0.057]}
  - {name: right/waist, mjcf_joint: vx300s_right/waist, type: revolute, role: arm, range: [-3.14158, 3.14158]}
  - {name: right/shoulder, mjcf_joint: vx300s_right/shoulder, type: revolute, role: arm, range: [-1.85005, 1.25664]}
  - {name: right/elbow, mjcf_joint: vx300s_right/elbow, type: revolute, role: arm, range: [-1.76278, 1.6057]}
  - {name: right/forearm_roll, mjcf_joint: vx300s_right/forearm_roll, type: revolute, role: arm, range: [-3.14158, 3.14158]}
  - {name: right/wrist_angle, mjcf_joint: vx300s_right/wrist_angle, type: revolute, role: arm, range: [-1.8675, 2.23402]}
  - {name: right/wrist_rotate, mjcf_joint: vx300s_right/wrist_rotate, type: revolute, role: arm, range: [-3.14158, 3.14158]}
  - {name: right/gripper, mjcf_joint: vx300s_right/left_finger, type: prismatic, role: gripper, range: [0.021, 0.057]}
cameras:
  - {name: top, width: 640, height: 480, fps: 50, vla_feature_key: observation.images.top}
  - {name: angle, width: 640, height: 480, fps: 50, vla_feature_key: observation.images.angle}
  - {name: front_close, width: 640, height: 480, fps: 50, vla_feature_key: observation.images.front_close}
  - {name: left_wrist, width: 640, height: 480, fps: 50, vla_feature_key: observation.images.left_wrist}
  - {name: right_wrist, width: 640, height: 480, fps: 50, vla_feature_key: observation.images.right_wrist}
action_groups:
  - group: 1
    control_mode: joint_position
    vla_action_key: action
    n_dof: 14
    arithmetic: float32
    dofs:
      - {joint: left/waist, actuator: {joint: vx300s_left/waist}}
      - {joint: left/shoulder, actuator: {joint: vx300s_left/shoulder}}
      - {joint: left/elbow, actuator: {joint: vx300s_left/elbow}}
      - {joint: left/forearm_roll, actuator: {joint: vx300s_left/forearm_roll}}
      - {joint: left/wrist_angle, actuator: {joint: vx300s_left/wrist_angle}}
      - {joint: left/wrist_rotate, actuator: {joint: vx300s_left/wrist_rotate}}
      - {joint: left/gripper, actuator: {joint: vx300s_left/left_finger}, mirrored_by: {joint: vx300s_left/right_finger}, scale: 0.03956, offset: 0.01844, gripper_convention: normalized_open_unit}
      - {joint: right/waist, actuator: {joint: vx300s_right/waist}}
      - {joint: right/shoulder, actuator: {joint: vx300s_right/shoulder}}
      - {joint: right/elbow, actuator: {joint: vx300s_right/elbow}}
      - {joint: right/forearm_roll, actuator: {joint: vx300s_right/forearm_roll}}
      - {joint: right/wrist_angle, actuator: {joint: vx300s_right/wrist_angle}}
      - {joint: right/wrist_rotate, actuator: {joint: vx300s_right/wrist_rotate}}
      - {joint: right/gripper, actuator: {joint: vx300s_right/left_finger}, mirrored_by: {joint: vx300s_right/right_finger}, scale: 0.03956, offset: 0.01844, gripper_convention: normalized_open_unit}
state:
  vla_feature_key: observation.state
  group: 1
capabilities:
  bimanual: true
  has_vision: true
