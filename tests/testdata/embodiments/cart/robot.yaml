# The throw-away test cart: one joint_position DoF on a rail, one camera.
schema_version: "0.1"
name: cart
description: A cart on one rail (rsim's throw-away test embodiment).
embodiment_kind: planar_pusher
embodiment_tags: [cart]
mjcf: robot.xml
joints:
  - {name: rail, type: prismatic, role: base}
cameras:
  - {name: side, width: 160, height: 120, fps: 10, vla_feature_key: observation.images.side}
action_groups:
  - group: 1
    control_mode: joint_position
    vla_action_key: action
    n_dof: 1
    dofs:
      - {joint: rail, actuator: rail}
state:
  vla_feature_key: observation.state
  group: 1
