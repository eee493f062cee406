# rsim's ur5e push_to_target suite: the task's protocol on rsim's own scene, 50 seeded episodes of 200
# control steps. A score here is rsim's, not a reference benchmark's.
id: rsim_ur5e_push_to_target
description: Push the 5 cm block onto the goal disc (UR5e, rsim scene).
embodiment: ur5e
tasks: [push_to_target]
episodes: 50
base_seed: 1000
max_steps: 200
