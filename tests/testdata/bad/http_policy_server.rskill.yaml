# Invalid on purpose: the served policy's url is http://, not ws://, and its mapping key is
# misspelt. Both rsim and the independent JSON Schema validator must refuse it.
name: OpenRAL/rskill-bad-server
version: 0.1.0
kind: vla
model_family: act
embodiment_tags: [aloha]
actuators_required: [{kind: joint_position, control_mode_semantics: {mode: absolute}}]
weights_uri: hf://lerobot/act_aloha_sim_transfer_cube_human
chunk_size: 16
latency_budget: {per_chunk_ms: 25}
policy_extras:
  server: {url: "http://gpu-box:8000", mappng: aloha_sim}
description: Broken fixture.
actions: [pick]
