# rsim's widowx put_on_towel suite: the task's protocol on rsim's own scene, 50 seeded episodes of 60
# control steps. A score here is rsim's, not a reference benchmark's.
id: rsim_widowx_put_on_towel
description: Put the spoon on the towel and let go (WidowX, Bridge-style, rsim scene).
embodiment: widowx
tasks: [put_on_towel]
episodes: 50
base_seed: 1000
max_steps: 60
