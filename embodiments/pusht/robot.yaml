# rsim's PushT: a round pusher on two slide joints over gym-pusht's 512 x 512-unit workspace
# (1 unit = 1 mm), rsim's own MJCF (gym-pusht runs on pymunk). One 2-DoF joint_position group:
# the action is gym-pusht's absolute pusher target (x, y) in [0, 512]^2 PushT units, mapped
# affinely onto the slide servos' ctrl in metres. PushT's y points down the image and the world's
# y points up, hence the y map's negative scale: ctrl_y = -0.001 * a_y + 0.512 (see robot.xml).
# The state is the pusher's position in the same units, like gym-pusht's agent_pos.
schema_version: "0.1"
name: pusht
description: PushT's 2-D point pusher (a 15 mm disc on x and y slides), rsim's own planar MJCF.
embodiment_kind: planar_pusher
embodiment_tags: [pusht]
mjcf: robot.xml
joints:
  - {name: pusher_x, type: prismatic, role: base}
  - {name: pusher_y, type: prismatic, role: base}
cameras:
  - {name: top, width: 96, height: 96, fps: 10, vla_feature_key: observation.image}
action_groups:
  - group: 1
    control_mode: joint_position
    vla_action_key: action
    n_dof: 2
    dofs:
      - {joint: pusher_x, actuator: pusher_x, scale: 0.001, offset: 0.0}
      - {joint: pusher_y, actuator: pusher_y, scale: -0.001, offset: 0.512}
state:
  vla_feature_key: observation.state
  group: 1
capabilities:
  has_vision: true
