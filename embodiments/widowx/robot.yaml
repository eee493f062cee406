# rsim's WidowX 250 s (BridgeData V2 / SimplerEnv arm): group 1 is the 6 arm joints as joint positions (key
# `action`); group 2 is the gripper, one DoF normalised 0 closed .. 1 open and mapped affinely onto the driven
# finger's travel 0.015 .. 0.037 m (the second finger follows through an MJCF equality). Cameras:
# `third_view_camera` (SimplerEnv's 3rd_view_camera: rsim names must start with a letter), 640 x 480 at fovy
# 42.1 deg, key camera1; `overview` (rsim's own view from across the table). See NOTES.md for the model's choices.
# Group 3 is a second mode: cartesian_delta 6 (Bridge / SimplerEnv's convention) over the same 6
# joints, through a differential-IK controller (NOTES.md, "Action modes"). A skill binds one of
# the two; binding both is refused.
schema_version: "0.1"
name: widowx
description: WidowX 250 s 6-DoF arm with a parallel gripper (Trossen wx250s), rsim's own MJCF.
embodiment_kind: manipulator
embodiment_tags: [widowx, widowx_250s, bridge, bridgedata_v2, oxe]
mjcf: robot.xml
joints:
  - {name: waist, type: revolute, role: arm, range: [-3.14158, 3.14158]}
  - {name: shoulder, type: revolute, role: arm, range: [-1.88496, 1.98968]}
  - {name: elbow, type: revolute, role: arm, range: [-2.14675, 1.6057]}
  - {name: forearm_roll, type: revolute, role: arm, range: [-3.14158, 3.14158]}
  - {name: wrist_angle, type: revolute, role: arm, range: [-1.74533, 2.14675]}
  - {name: wrist_rotate, type: revolute, role: arm, range: [-3.14158, 3.14158]}
  - {name: gripper, mjcf_joint: left_finger, type: prismatic, role: gripper, range: [0.015, 0.037]}
cameras:
  - {name: third_view_camera, width: 640, height: 480, fps: 5, vla_feature_key: observation.images.camera1}
  - {name: overview, width: 640, height: 480, fps: 5, vla_feature_key: observation.images.overview}
action_groups:
  - group: 1
    control_mode: joint_position
    vla_action_key: action
    n_dof: 6
    dofs:
      - {joint: waist, actuator: waist}
      - {joint: shoulder, actuator: shoulder}
      - {joint: elbow, actuator: elbow}
      - {joint: forearm_roll, actuator: forearm_roll}
      - {joint: wrist_angle, actuator: wrist_angle}
      - {joint: wrist_rotate, actuator: wrist_rotate}
  - group: 2
    control_mode: gripper_position
    vla_action_key: action.gripper
    n_dof: 1
    dofs:
      - {joint: gripper, actuator: gripper, scale: 0.022, offset: 0.015, gripper_convention: normalized_open_unit}
  - group: 3
    control_mode: cartesian_delta
    vla_action_key: action
    n_dof: 6
    controller:
      drives_group: 1
      site: gripper_site
      frame: base
      frame_body: wx250s/base_link
      rotation: rpy
      position_scale: 1.0
      rotation_scale: 1.0
      max_joint_step: 0.5
      convention: "Bridge / SimplerEnv's WidowX end-effector delta (arm_pd_ee_target_delta_pose_align2): metres and radians unscaled, roll-pitch-yaw, base frame"
state:
  vla_feature_key: observation.state
  group: 1
capabilities:
  has_vision: true
  can_lift_kg: 0.25
