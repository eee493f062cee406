# Invalid on purpose: chunk_size is a string and the name has no owner. Both rsim and the
# independent JSON Schema validator must refuse it.
name: no-slash
version: 0.1.0
kind: vla
model_family: act
embodiment_tags: [aloha]
actuators_required: [{kind: joint_position, control_mode_semantics: {mode: absolute}}]
weights_uri: hf://lerobot/act_aloha_sim_transfer_cube_human
chunk_size: "16"
latency_budget: {per_chunk_ms: 25}
description: Broken fixture.
actions: [pick]
