# rsim's sawyer push suite: the task's protocol on rsim's own scene, 50 seeded episodes of 500
# control steps. A score here is rsim's, not a reference benchmark's.
id: rsim_sawyer_push
description: Push the puck onto the goal (Sawyer, Meta-World push-style, rsim scene).
embodiment: sawyer
tasks: [push]
episodes: 50
base_seed: 1000
max_steps: 500
