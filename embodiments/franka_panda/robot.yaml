# rsim's Franka Emika Panda: a 7-DoF joint-position arm group (group 1, key `action`) and a
# one-DoF gripper group (group 2). The gripper DoF is normalised (0 closed, 1 open) and maps
# affinely onto the driven finger's travel, 0 ... 0.04 m; the second finger follows through an
# MJCF equality. See NOTES.md for the model's choices.
# Group 3 is a second mode: cartesian_delta 6 (LIBERO's convention) over the same 7 joints as
# group 1, through a differential-IK controller (NOTES.md, "Action modes"). A skill binds one of
# the two; binding both is refused.
schema_version: "0.1"
name: franka_panda
description: Franka Emika Panda (7-DoF arm with a two-finger parallel gripper), rsim's own MJCF.
embodiment_kind: manipulator
embodiment_tags: [franka_panda]
mjcf: robot.xml
joints:
  - {name: joint1, type: revolute, role: arm, range: [-2.8973, 2.8973]}
  - {name: joint2, type: revolute, role: arm, range: [-1.7628, 1.7628]}
  - {name: joint3, type: revolute, role: arm, range: [-2.8973, 2.8973]}
  - {name: joint4, type: revolute, role: arm, range: [-3.0718, -0.0698]}
  - {name: joint5, type: revolute, role: arm, range: [-2.8973, 2.8973]}
  - {name: joint6, type: revolute, role: arm, range: [-0.0175, 3.7525]}
  - {name: joint7, type: revolute, role: arm, range: [-2.8973, 2.8973]}
  - {name: gripper, mjcf_joint: finger_joint1, type: prismatic, role: gripper, range: [0.0, 0.04]}
cameras:
  - {name: agentview, width: 256, height: 256, fps: 20, vla_feature_key: observation.images.camera1}
  - {name: eye_in_hand, width: 256, height: 256, fps: 20, vla_feature_key: observation.images.camera2}
action_groups:
  - group: 1
    control_mode: joint_position
    vla_action_key: action
    n_dof: 7
    dofs:
      - {joint: joint1, actuator: actuator1}
      - {joint: joint2, actuator: actuator2}
      - {joint: joint3, actuator: actuator3}
      - {joint: joint4, actuator: actuator4}
      - {joint: joint5, actuator: actuator5}
      - {joint: joint6, actuator: actuator6}
      - {joint: joint7, actuator: actuator7}
  - group: 2
    control_mode: gripper_position
    vla_action_key: action.gripper
    n_dof: 1
    dofs:
      - {joint: gripper, actuator: gripper, scale: 0.04, offset: 0.0, gripper_convention: normalized_open_unit}
  - group: 3
    control_mode: cartesian_delta
    vla_action_key: action
    n_dof: 6
    controller:
      drives_group: 1
      site: grip_site
      frame: base
      frame_body: link0
      rotation: axis_angle
      position_scale: 0.05
      rotation_scale: 0.5
      action_clip: 1.0
      max_joint_step: 0.2
      nullspace_gain: 0.05
      posture: [0, 0, 0, -1.57079, 0, 1.57079, -0.7853]
      convention: "LIBERO's 7-D end-effector delta (robosuite OSC_POSE): actions in [-1, 1], 0.05 m and 0.5 rad per unit, axis-angle, base frame"
state:
  vla_feature_key: observation.state
  group: 1
capabilities:
  has_vision: true
  can_lift_kg: 3.0
