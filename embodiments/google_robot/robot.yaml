# rsim's Google Robot (RT-1 class): a 7-DoF arm (group 1, joint_position, radians) and a two-finger gripper
# (group 2, gripper_position, one normalised DoF: 0 closed (finger 1.3 rad) .. 1 open (finger 0.01 rad), mapped
# onto the right finger's servo; the left finger mirrors it through an MJCF equality). Fixed base.
# See NOTES.md for the model's choices.
# Group 3 is a second mode: cartesian_delta 6 (SimplerEnv's RT-1 convention) over the same 7
# joints, through a differential-IK controller (NOTES.md, "Action modes"). A skill binds one of
# the two; binding both is refused.
schema_version: "0.1"
name: google_robot
description: Everyday Robots / RT-1 class mobile manipulator (fixed base), 7-DoF arm and two revolute fingers, rsim's own MJCF.
embodiment_kind: mobile_manipulator
embodiment_tags: [google_robot]
mjcf: robot.xml
joints:
  - {name: joint_torso, type: revolute, role: arm, range: [-4.49, 1.35]}
  - {name: joint_shoulder, type: revolute, role: arm, range: [-2.66, 3.18]}
  - {name: joint_bicep, type: revolute, role: arm, range: [-2.13, 3.71]}
  - {name: joint_elbow, type: revolute, role: arm, range: [-2.05, 3.79]}
  - {name: joint_forearm, type: revolute, role: arm, range: [-2.92, 2.92]}
  - {name: joint_wrist, type: revolute, role: arm, range: [-1.79, 1.79]}
  - {name: joint_gripper, type: revolute, role: arm, range: [-4.49, 1.35]}
  - {name: gripper, mjcf_joint: joint_finger_right, type: revolute, role: gripper, range: [0.01, 1.3]}
cameras:
  - {name: overhead_camera, width: 640, height: 512, fps: 3, vla_feature_key: observation.images.camera1}
  - {name: side, width: 640, height: 512, fps: 3, vla_feature_key: observation.images.camera2}
action_groups:
  - group: 1
    control_mode: joint_position
    vla_action_key: action
    n_dof: 7
    dofs:
      - {joint: joint_torso, actuator: torso}
      - {joint: joint_shoulder, actuator: shoulder}
      - {joint: joint_bicep, actuator: bicep}
      - {joint: joint_elbow, actuator: elbow}
      - {joint: joint_forearm, actuator: forearm}
      - {joint: joint_wrist, actuator: wrist}
      - {joint: joint_gripper, actuator: gripper_roll}
  - group: 2
    control_mode: gripper_position
    vla_action_key: action.gripper
    n_dof: 1
    dofs:
      - {joint: gripper, actuator: gripper, scale: -1.29, offset: 1.3, gripper_convention: normalized_open_unit}
  - group: 3
    control_mode: cartesian_delta
    vla_action_key: action
    n_dof: 6
    controller:
      drives_group: 1
      site: tcp
      frame: base
      frame_body: base_link
      rotation: axis_angle
      position_scale: 1.0
      rotation_scale: 1.0
      max_joint_step: 0.5
      nullspace_gain: 0.05
      posture: [-0.4, 0.2, 0, 1.4, 0, 1.5, 0]
      convention: "SimplerEnv's RT-1 end-effector delta (arm_pd_ee_delta_pose): metres and radians unscaled, axis-angle, base frame"
state:
  vla_feature_key: observation.state
  group: 1
capabilities:
  has_vision: true
  can_lift_kg: 0.5
