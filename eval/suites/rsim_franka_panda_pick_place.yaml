# rsim's franka_panda pick_place suite: the task's protocol on rsim's own scene, 50 seeded episodes of 300
# control steps. A score here is rsim's, not a reference benchmark's.
id: rsim_franka_panda_pick_place
description: Pick the 5 cm cube and place it in the basket (Franka Panda, LIBERO-style, rsim scene).
embodiment: franka_panda
tasks: [pick_place]
episodes: 50
base_seed: 1000
max_steps: 300
