# The robot file a third party writes for arm.xml: rsim verifies it against the compiled scene.
name: custom_arm
description: Three-joint test arm with a wrist camera (rsim custom-embodiment tests).
embodiment_kind: manipulator
embodiment_tags: [custom]
mjcf: arm.xml
joints:
  - {name: yaw, type: revolute, role: arm, range: [-3, 3]}
  - {name: pitch, type: revolute, role: arm, range: [-1.5, 1.5]}
  - {name: elbow, type: revolute, role: arm, range: [-2, 2]}
cameras:
  - {name: wrist, mjcf_camera: wrist_cam, width: 160, height: 120, fps: 10, vla_feature_key: observation.images.wrist}
action_groups:
  - group: 2
    control_mode: joint_position
    vla_action_key: action.arm
    n_dof: 3
    dofs:
      - {joint: yaw, actuator: yaw}
      - {joint: pitch, actuator: pitch}
      - {joint: elbow, actuator: elbow}
