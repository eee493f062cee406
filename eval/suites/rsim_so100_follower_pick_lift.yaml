# rsim's so100_follower pick_lift suite: the task's protocol on rsim's own scene, 50 seeded episodes of 150
# control steps. A score here is rsim's, not a reference benchmark's.
id: rsim_so100_follower_pick_lift
description: Lift the 2.5 cm cube 5 cm (SO-100 follower, rsim scene).
embodiment: so100_follower
tasks: [pick_lift]
episodes: 50
base_seed: 1000
max_steps: 150
