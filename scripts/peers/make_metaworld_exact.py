"""Meta-World's own step on rsim's MuJoCo: the implementation-exactness fixtures.

Runs in .venv-metaworld-exact (scripts/peers/setup_metaworld_venv.sh --exact): Meta-World 3.1.1's
code on mujoco 3.17.0, rsim's version, so a difference from rsim is in what the code does, not in
the physics version. For every recorded episode of tests/testdata/metaworld/episodes/ it loads the
ledger entry's state (as rsim's reset does), replays the same float32 actions through Meta-World's
env.step and writes, per step, the hand and object positions of the observation and
info["success"] to tests/testdata/metaworld/exact/<task>.json.

One shim, labelled in every file it writes: Meta-World's reset_mocap_welds assigns 11 values to
each weld's eq_data, which has 12 fields since MuJoCo 3.4; the shim assigns the same 11 values to
the first 11 fields (the layout is unchanged), as task.yaml's model_writes does in rsim.

Usage: .venv-metaworld-exact/bin/python scripts/peers/make_metaworld_exact.py
"""

from __future__ import annotations

import json
import pathlib
from importlib import metadata

import mujoco
import numpy as np

import metaworld
import metaworld.sawyer_xyz_env as sawyer_xyz_env

ROOT = pathlib.Path(__file__).resolve().parents[2]
TASKS = {"reach": "reach-v3", "push": "push-v3", "pick_place": "pick-place-v3"}
SHIM = "reset_mocap_welds writes its 11 values into the first 11 of MuJoCo 3.17's 12 eq_data fields"


def reset_mocap_welds(self) -> None:
    for i in range(self.model.eq_data.shape[0]):
        if self.model.eq_type[i] == mujoco.mjtEq.mjEQ_WELD:
            self.model.eq_data[i][:11] = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 5.0]


def load_state(env, entry: dict) -> None:
    d = env.data
    d.qpos[:] = entry["qpos"]
    d.qvel[:] = entry["qvel"]
    d.qacc_warmstart[:] = entry["qacc_warmstart"]
    d.ctrl[:] = entry["ctrl"]
    d.mocap_pos[:] = np.reshape(entry["mocap_pos"], (1, 3))
    d.mocap_quat[:] = np.reshape(entry["mocap_quat"], (1, 4))
    d.time = entry["time"]
    mujoco.mj_forward(env.model, d)


def main() -> None:
    sawyer_xyz_env.SawyerMocapBase.reset_mocap_welds = reset_mocap_welds
    versions = {d: metadata.version(d) for d in ("metaworld", "mujoco", "numpy", "gymnasium")}
    out_dir = ROOT / "tests/testdata/metaworld/exact"
    out_dir.mkdir(parents=True, exist_ok=True)
    mt = metaworld.MT10(seed=1000)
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
            for action in episode["actions"]:
                obs, _, _, _, info = env.step(np.asarray(action, dtype=np.float32))
                hand.append([float(x) for x in obs[0:3]])
                obj.append([float(x) for x in obs[4:7]])
                success.append(bool(info["success"]))
            episodes.append({"episode": episode["episode"], "seed": episode["seed"],
                             "hand_pos": hand, "obj_pos": obj, "success": success})
        (out_dir / f"{rsim_name}.json").write_text(json.dumps(
            {"task": env_name, "versions": versions, "shim": SHIM, "episodes": episodes}) + "\n")
        print(f"{env_name}: {len(episodes)} episodes replayed on mujoco {versions['mujoco']}")


if __name__ == "__main__":
    main()
