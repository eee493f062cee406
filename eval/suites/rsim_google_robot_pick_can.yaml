# rsim's google_robot pick_can suite: the task's protocol on rsim's own scene, 50 seeded episodes of 80
# control steps. A score here is rsim's, not a reference benchmark's.
id: rsim_google_robot_pick_can
description: Pick up the coke can and lift it 5 cm (Google Robot, SimplerEnv-style, rsim scene).
embodiment: google_robot
tasks: [pick_can]
episodes: 50
base_seed: 1000
max_steps: 80
