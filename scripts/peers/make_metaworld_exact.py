"""Meta-World's own step on rsim's MuJoCo: the implementation-exactness fixtures.

Runs in .venv-metaworld-exact (scripts/peers/setup_metaworld_venv.sh --exact): Meta-World 3.1.1's
code on mujoco 3.17.0, rsim's version, so a difference from rsim is in what the code does, not in
the physics version. For every recorded episode of tests/testdata/metaworld/episodes/ it loads the
ledger entry's state (as rsim's reset does), replays the same float32 actions through Meta-World's
env.step and writes, per step, the hand and object positions of the observation and
info["success"], and the whole observation after the last step, to
tests/testdata/metaworld/exact/<task>.json.

One shim, labelled in every file it writes: Meta-World's reset_mocap_welds assigns 11 values to
each weld's eq_data, which has 12 fields since MuJoCo 3.4; the shim assigns the same 11 values to
the first 11 fields (the layout is unchanged), as task.yaml's model_writes does in rsim.

With --success FILE it also runs Meta-World's own scripted policy from every ledger entry (the
policy's first observation is the ledger's, the one Meta-World's reset returned) on 3.17.0 and
writes its per-episode success in make_metaworld_ledger.py's --success format: the third column
of the side-by-side, which separates rsim from the MuJoCo version gap.

Usage: .venv-metaworld-exact/bin/python scripts/peers/make_metaworld_exact.py \
    [--success tests/testdata/metaworld/policy_success_mujoco_3.17.json]
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys
from importlib import metadata

import mujoco
import numpy as np

import metaworld
import metaworld.policies as policies
import metaworld.sawyer_xyz_env as sawyer_xyz_env

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from make_metaworld_ledger import EPISODES  # noqa: E402
from make_metaworld_ledger import TASKS as LEDGER_TASKS  # noqa: E402

TASKS = {rsim_name: env_name for env_name, (_, rsim_name) in LEDGER_TASKS.items()}
SHIM = "reset_mocap_welds writes its 11 values into the first 11 of MuJoCo 3.17's 12 eq_data fields"


def reset_mocap_welds(self) -> None:
    for i in range(self.model.eq_data.shape[0]):
        if self.model.eq_type[i] == mujoco.mjtEq.mjEQ_WELD:
            self.model.eq_data[i][:11] = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 5.0]


def load_state(env, entry: dict) -> None:
    """The ledger's episode, as rsim's reset loads it: the model fields and goal Meta-World's reset
    wrote on its own mujoco (this run's reset, on 3.17.0, settles slightly differently), then the
    state."""
    m = env.model
    for body, pos in entry["model"]["body_pos"].items():
        m.body(body).pos = pos
    for body, quat in entry["model"]["body_quat"].items():
        m.body(body).quat = quat
    for site, pos in entry["model"]["site_pos"].items():
        m.site(site).pos = pos
    env._target_pos = np.asarray(entry["goal"], dtype=np.float64)
    env._prev_obs = np.asarray(entry["obs"][:18], dtype=np.float64)
    d = env.data
    d.qpos[:] = entry["qpos"]
    d.qvel[:] = entry["qvel"]
    d.qacc_warmstart[:] = entry["qacc_warmstart"]
    d.ctrl[:] = entry["ctrl"]
    d.mocap_pos[:] = np.reshape(entry["mocap_pos"], (1, 3))
    d.mocap_quat[:] = np.reshape(entry["mocap_quat"], (1, 4))
    d.time = entry["time"]
    mujoco.mj_forward(env.model, d)


def policy_successes(env, tasks, ledger: dict, policy_name: str) -> list[bool]:
    """Meta-World's policy from each ledger entry: success at any of max_path_length steps."""
    policy = getattr(policies, policy_name)()
    successes = []
    for i, entry in enumerate(ledger["entries"][:EPISODES]):
        env.set_task(tasks[i])
        env.reset()
        load_state(env, entry)
        obs, ever = np.asarray(entry["obs"], dtype=np.float64), False
        for _ in range(env.max_path_length):
            obs, _, _, truncated, info = env.step(np.asarray(policy.get_action(obs), np.float32))
            ever = ever or bool(info["success"])
            if truncated:
                break
        successes.append(ever)
    return successes


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--success", type=pathlib.Path, help="also run Meta-World's policies")
    args = parser.parse_args()
    sawyer_xyz_env.SawyerMocapBase.reset_mocap_welds = reset_mocap_welds
    versions = {d: metadata.version(d) for d in ("metaworld", "mujoco", "numpy", "gymnasium")}
    out_dir = ROOT / "tests/testdata/metaworld/exact"
    out_dir.mkdir(parents=True, exist_ok=True)
    mt = metaworld.MT10(seed=1000)
    success_table = {"versions": versions, "shim": SHIM, "benchmark_seed": 1000, "tasks": {}}
    for rsim_name, env_name in TASKS.items():
        fixture = json.loads((ROOT / f"tests/testdata/metaworld/episodes/{rsim_name}.json").read_text())
        ledger = json.loads((ROOT / f"embodiments/sawyer/metaworld_ledger/{rsim_name}.json").read_text())
        env = mt.train_classes[env_name]()
        tasks = [t for t in mt.train_tasks if t.env_name == env_name]
        episodes = []
        for episode in fixture["episodes"]:
            env.set_task(tasks[episode["episode"]])
            env.reset()
            load_state(env, ledger["entries"][episode["episode"]])
            hand, obj, success = [], [], []
            obs = None
            for action in episode["actions"]:
                obs, _, _, _, info = env.step(np.asarray(action, dtype=np.float32))
                hand.append([float(x) for x in obs[0:3]])
                obj.append([float(x) for x in obs[4:7]])
                success.append(bool(info["success"]))
            episodes.append({"episode": episode["episode"], "seed": episode["seed"],
                             "hand_pos": hand, "obj_pos": obj, "success": success,
                             "final_obs": [float(x) for x in obs]})
        (out_dir / f"{rsim_name}.json").write_text(json.dumps(
            {"task": env_name, "versions": versions, "shim": SHIM, "episodes": episodes}) + "\n")
        print(f"{env_name}: {len(episodes)} episodes replayed on mujoco {versions['mujoco']}")
        if args.success:
            policy_name = LEDGER_TASKS[env_name][0]
            per_episode = policy_successes(env, tasks, ledger, policy_name)
            success_table["tasks"][rsim_name] = {"policy": policy_name,
                                                 "successes": int(sum(per_episode)),
                                                 "episodes": len(per_episode),
                                                 "per_episode": per_episode}
            print(f"  {policy_name} from the ledger on mujoco {versions['mujoco']}: "
                  f"{sum(per_episode)}/{len(per_episode)}")
    if args.success:
        args.success.write_text(json.dumps(success_table, indent=1) + "\n")


if __name__ == "__main__":
    main()
