# Meta-World 3.1.1's Sawyer as its own scenes ship it (.deps/metaworld-3.1.1/assets/, unpacked by
# scripts/fetch_metaworld.sh): the arm has no joint actuators; a weld equality ties the hand to
# the `mocap` body, which the action moves. Group 1 is Meta-World's xyz delta: mocap_pos +=
# clip(a, -1, 1) * 0.01 in float32, mocap_quat = (1, 0, 1, 0), as set_xyz_action writes them (the
# task clips mocap_pos to its box). Group 2 is the grip effort: ctrl = (g, -g) on the two finger
# servos, -1 open .. +1 closed. See NOTES.md, "Meta-World's own tasks".
schema_version: "0.1"
name: sawyer_metaworld
description: Meta-World 3.1.1's mocap-driven Sawyer with its two-finger gripper, loaded from its wheel.
embodiment_kind: manipulator
embodiment_tags: [sawyer]
actuator_groups: robot_file
joints:
  - {name: right_j0, type: revolute, role: arm}
  - {name: right_j1, type: revolute, role: arm}
  - {name: right_j2, type: revolute, role: arm}
  - {name: right_j3, type: revolute, role: arm}
  - {name: right_j4, type: revolute, role: arm}
  - {name: right_j5, type: revolute, role: arm}
  - {name: right_j6, type: revolute, role: arm}
  - {name: gripper, mjcf_joint: r_close, type: prismatic, role: gripper, range: [0, 0.04]}
cameras:
  - {name: corner2, width: 480, height: 480, fps: 80, vla_feature_key: observation.images.camera1}
action_groups:
  - group: 1
    control_mode: cartesian_delta
    vla_action_key: action
    n_dof: 3
    arithmetic: float32
    controller:
      type: mocap_weld
      mocap_body: mocap
      mocap_quat: [1, 0, 1, 0]
      site: endEffector
      frame: world
      rotation: none
      position_scale: 0.01
      action_clip: 1.0
      convention: "Meta-World's set_xyz_action: clip(a, -1, 1) * action_scale 1/100 onto the mocap body"
  - group: 2
    control_mode: gripper_position
    vla_action_key: action.gripper
    n_dof: 1
    arithmetic: float32
    dofs:
      - {joint: gripper, actuator: {joint: r_close}, mirrored_by: {joint: l_close},
         gripper_convention: normalized_open_symmetric}
capabilities:
  has_vision: true
