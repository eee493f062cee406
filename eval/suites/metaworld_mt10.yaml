# Meta-World 3.1.1's MT10 benchmark: its ten tasks on Meta-World's own scenes (loaded from its
# wheel, unmodified and hash-checked), 50 episodes each. Episode i of a task starts where
# Meta-World's own reset left MT10(seed=1000)'s variation i of that task (the task's ledger; every
# ledger's sha256 is pinned below and recorded with every result); the step, observation and
# success are Meta-World's, held to its own episodes by the parity test below. 500 steps
# (max_path_length), success at any step; the score is the mean success rate over the ten tasks.
# One suite per task (metaworld_<task>) runs each alone.
id: metaworld_mt10
description: Meta-World's MT10, its ten tasks on their own scenes.
embodiment: sawyer
tasks: [reach_metaworld, push_metaworld, pick_place_metaworld, door_open_metaworld, drawer_open_metaworld, drawer_close_metaworld, button_press_topdown_metaworld, peg_insert_side_metaworld, window_open_metaworld, window_close_metaworld]
episodes: 50
base_seed: 1000
max_steps: 500
reference:
  benchmark: Meta-World MT10
  package: metaworld
  version: 3.1.1
  protocol: "metaworld.MT10(seed=1000): per task, episode i on variation i of the task's 50 (seed 1000 + i names the ledger entry), 500 control steps at 80 Hz (frame_skip 5), success when info['success'] is set at any step; the mean of the ten success rates"
  scene_sha256:
    ../.deps/metaworld-3.1.1/assets/sawyer_xyz/sawyer_button_press_topdown.xml: 40a5fd5df87fc759259ac166906795288b33a3529f14f11812d8b75fe346f958
    ../.deps/metaworld-3.1.1/assets/sawyer_xyz/sawyer_door_pull.xml: f14cdb95f214dc13959351585b8a41b77f8876b112405d05f3e927ecac74513a
    ../.deps/metaworld-3.1.1/assets/sawyer_xyz/sawyer_drawer.xml: 2a2f29aa47ab399e16fe69c5428d2e14777842baf3e27b68a5b28884d1e14d59
    ../.deps/metaworld-3.1.1/assets/sawyer_xyz/sawyer_peg_insertion_side.xml: a001c569cf11268ddad29a026ed3b1d00c81262139c5f0b9835f2c92a6d1434b
    ../.deps/metaworld-3.1.1/assets/sawyer_xyz/sawyer_pick_place_v3.xml: aa58548b2b1dab4a29ad466abb2b840159244816b5df1030657feb06202f19ed
    ../.deps/metaworld-3.1.1/assets/sawyer_xyz/sawyer_push_v3.xml: 8c4bf7169be4f3c666811930aa13682e755b43a8e6e8186265a0a8e9815ae502
    ../.deps/metaworld-3.1.1/assets/sawyer_xyz/sawyer_reach_v3.xml: bc0427293317164af71c82e9fd41a5fa568c3185a97d92da8e57e4e39254361c
    ../.deps/metaworld-3.1.1/assets/sawyer_xyz/sawyer_window_horizontal.xml: b5f6e85b3a73d2418c75fd16a4cf8d760f9fb05f2b6d66117fb1d3e967f24035
    sawyer/metaworld_assets.sha256: dc1cb0be9fe855360280d5a44d4d00d12662fbffe644e55072d2d692d75c6caf
    sawyer/metaworld_ledger/button_press_topdown.json: 257572e2d64abffb06d3362dd8f3e4acc82df73e174168ec5871d3af362241b5
    sawyer/metaworld_ledger/door_open.json: faf10f509f7e1f860383f7c31f1b0465871f9b8134ed041937992439247fd361
    sawyer/metaworld_ledger/drawer_close.json: 27d79bb9924a11511e77e5a92dceb711f8733cb17069177e12142135cdabbb77
    sawyer/metaworld_ledger/drawer_open.json: 4f68fe58619df838b5bf130a85979434f8e819071ca22badaf5c3c6d3f484a75
    sawyer/metaworld_ledger/peg_insert_side.json: 6a833c79ffa8659ecb788db246939ca99578745485ac4258053163cf3acf9df6
    sawyer/metaworld_ledger/pick_place.json: f095dee5e3419bc7787377cb4e8feef471e2f0de22bb3374ed42bc88a6de95c8
    sawyer/metaworld_ledger/push.json: 4e870f388e96abe7165aeb9cf85917f9b41f50a58f0f2dee396aa6b5bbca691c
    sawyer/metaworld_ledger/reach.json: c94f5e4926aa9de7460497cf418195b41418b3182a4407998e0e0c1b684eec7e
    sawyer/metaworld_ledger/window_close.json: 516dd10958f531339b521df47ef548787a23766338b9af44ea628602be9b3ac9
    sawyer/metaworld_ledger/window_open.json: 2c485acd2820636d6546246e3117fc71f903d35f0aa1577731fad6d0792617e1
  parity_test: Tasks/MetaWorldParity.OnTheSameMujocoRsimIsMetaWorldStepForStep
