# rsim's PushT suite: gym-pusht's protocol (300 steps at 10 Hz, the same reset ranges) on rsim's
# own planar MuJoCo scene, 50 seeded episodes. Scored like Diffusion Policy's PushT results: the
# average over episodes of the best coverage reached (success, coverage >= 0.95, is recorded
# beside it). Its id is not gym-pusht's: a score here is not a gym-pusht score.
id: rsim_pusht
description: Push the T block onto the goal T (PushT, rsim's planar scene); score = average max coverage.
embodiment: pusht
tasks: [push_t]
episodes: 50
base_seed: 1000
max_steps: 300
score: avg_max_reward
render:
  width: 96
  height: 96
  shadows: false
  msaa_samples: 0
