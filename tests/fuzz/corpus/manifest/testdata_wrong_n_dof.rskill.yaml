# A custom-embodiment skill that fits arm.xml as arm_robot.yaml describes it.
name: thirdparty/reach-custom-arm
version: 0.1.0
kind: vla
model_family: act
embodiment_tags: [custom]
embodiment_extra:
  sensors: [{modality: rgb, vla_feature_key: observation.images.wrist, min_width: 160, min_height: 120}]
  actuators: [{kind: joint_position, n_dof: 4, vla_action_key: action.arm, control_mode_semantics: {mode: absolute, joint_order: [yaw, pitch, elbow, roll]}}]
actuators_required: [{kind: joint_position, n_dof: 4, vla_action_key: action.arm, control_mode_semantics: {mode: absolute, joint_order: [yaw, pitch, elbow, roll]}}]
sensors_required: [{modality: rgb, vla_feature_key: observation.images.wrist, min_width: 160, min_height: 120}]
weights_uri: hf://thirdparty/reach-custom-arm
chunk_size: 10
latency_budget: {per_chunk_ms: 20}
description: Reaching on a user-supplied three-joint arm (test fixture).
actions: [reach]
