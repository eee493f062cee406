"""Runs Meta-World 3.1.1 itself and writes what rsim's Meta-World suites are checked against.

For each MT10 task (metaworld.MT10(seed=BENCHMARK_SEED), variation i for episode i):

  LEDGER/<task>.json     the state after Meta-World's reset for every episode of the suite: the
                         variation's rand_vec, qpos, qvel, qacc_warmstart, ctrl, the mocap pose,
                         the goal, and every model value the reset wrote (site_pos, body_pos,
                         body_quat, eq_data that differ from the freshly compiled scene). rsim's
                         reset for episode i loads entry i, as LIBERO's init-state files are used.
  FIXTURES/<task>.json   for a few episodes: Meta-World's own scripted policy's float32 actions
                         and, per step, the hand position, the object position and info["success"]
                         (the recorded parity fixtures; ctest replays them without Python).
  SUCCESS (a JSON file)  Meta-World's scripted policy on Meta-World, every suite episode: success
                         at any step of 500 (the reference column of the side-by-side).

Usage (in .venv-metaworld, scripts/peers/setup_metaworld_venv.sh):
  .venv-metaworld/bin/python scripts/peers/make_metaworld_ledger.py \
      --ledger embodiments/sawyer/metaworld_ledger --fixtures tests/testdata/metaworld/episodes \
      --success results/parity/2026-12-24_metaworld_policies_on_metaworld.json
"""

from __future__ import annotations

import argparse
import hashlib
import json
import pathlib
import sys
from importlib import metadata

import mujoco
import numpy as np

import metaworld
import metaworld.policies as policies

BENCHMARK_SEED = 1000  # metaworld.MT10(seed=...): which 50 variations each task has
EPISODES = 50  # the suite's episodes: variation i for episode i, seed BASE_SEED + i
BASE_SEED = 1000
FIXTURE_EPISODES = 2  # recorded action sequences per task

# MT10 task -> (Meta-World's scripted policy, rsim's task name)
TASKS = {
    "reach-v3": ("SawyerReachV3Policy", "reach"),
    "push-v3": ("SawyerPushV3Policy", "push"),
    "pick-place-v3": ("SawyerPickPlaceV3Policy", "pick_place"),
    "door-open-v3": ("SawyerDoorOpenV3Policy", "door_open"),
    "drawer-open-v3": ("SawyerDrawerOpenV3Policy", "drawer_open"),
    "drawer-close-v3": ("SawyerDrawerCloseV3Policy", "drawer_close"),
    "button-press-topdown-v3": ("SawyerButtonPressTopdownV3Policy", "button_press_topdown"),
    "peg-insert-side-v3": ("SawyerPegInsertionSideV3Policy", "peg_insert_side"),
    "window-open-v3": ("SawyerWindowOpenV3Policy", "window_open"),
    "window-close-v3": ("SawyerWindowCloseV3Policy", "window_close"),
}


def floats(a) -> list[float]:
    return [float(x) for x in np.asarray(a, dtype=np.float64).ravel()]


def named(model: mujoco.MjModel, kind: mujoco.mjtObj, index: int) -> str:
    return mujoco.mj_id2name(model, kind, index) or f"#{index}"


def model_writes(env, pristine: mujoco.MjModel) -> dict:
    """Every model value the reset changed from the freshly compiled scene, by name."""
    m = env.model
    out: dict = {"site_pos": {}, "body_pos": {}, "body_quat": {}, "eq_data": {}}
    for i in range(m.nsite):
        if not np.array_equal(m.site_pos[i], pristine.site_pos[i]):
            out["site_pos"][named(m, mujoco.mjtObj.mjOBJ_SITE, i)] = floats(m.site_pos[i])
    for i in range(m.nbody):
        if not np.array_equal(m.body_pos[i], pristine.body_pos[i]):
            out["body_pos"][named(m, mujoco.mjtObj.mjOBJ_BODY, i)] = floats(m.body_pos[i])
        if not np.array_equal(m.body_quat[i], pristine.body_quat[i]):
            out["body_quat"][named(m, mujoco.mjtObj.mjOBJ_BODY, i)] = floats(m.body_quat[i])
    for i in range(m.neq):
        if not np.array_equal(m.eq_data[i], pristine.eq_data[i]):
            out["eq_data"][str(i)] = floats(m.eq_data[i])
    return out


def state(env) -> dict:
    d = env.data
    return {
        "qpos": floats(d.qpos),
        "qvel": floats(d.qvel),
        "qacc_warmstart": floats(d.qacc_warmstart),
        "ctrl": floats(d.ctrl),
        "mocap_pos": floats(d.mocap_pos),
        "mocap_quat": floats(d.mocap_quat),
        "time": float(d.time),
    }


def scene_file(env) -> str:
    path = pathlib.Path(env.model_name)
    return str(path.relative_to(path.parents[1]))  # sawyer_xyz/<file>.xml


def run(ledger_dir: pathlib.Path, fixture_dir: pathlib.Path, success_file: pathlib.Path) -> None:
    mt = metaworld.MT10(seed=BENCHMARK_SEED)
    versions = {d: metadata.version(d) for d in ("metaworld", "mujoco", "numpy", "gymnasium")}
    ledger_dir.mkdir(parents=True, exist_ok=True)
    fixture_dir.mkdir(parents=True, exist_ok=True)
    success_table = {"versions": versions, "benchmark_seed": BENCHMARK_SEED, "tasks": {}}
    for env_name, (policy_name, rsim_name) in TASKS.items():
        tasks = [t for t in mt.train_tasks if t.env_name == env_name]
        env = mt.train_classes[env_name]()
        pristine = mujoco.MjModel.from_xml_path(env.model_name)
        policy = getattr(policies, policy_name)()
        entries, fixtures, successes = [], [], []
        for i in range(EPISODES):
            env.set_task(tasks[i])
            obs, _ = env.reset()
            # rsim's observation does not clip the goal: it must lie in the goal space.
            assert env.goal_space.contains(env._target_pos.astype(env.goal_space.dtype)), env_name
            entry = {"episode": i, "seed": BASE_SEED + i, "variation": i,
                     "rand_vec": floats(env._last_rand_vec), "goal": floats(env._target_pos)}
            entry.update(state(env))
            entry["model"] = model_writes(env, pristine)
            entry["obs"] = floats(obs)
            entries.append(entry)
            actions, hand, obj, success = [], [], [], []
            ever = False
            for _ in range(env.max_path_length):
                action = np.asarray(policy.get_action(obs), dtype=np.float32)
                obs, _, _, truncated, info = env.step(action)
                ever = ever or bool(info["success"])
                if i < FIXTURE_EPISODES:
                    actions.append(floats(action))
                    hand.append(floats(obs[0:3]))
                    obj.append(floats(obs[4:7]))
                    success.append(bool(info["success"]))
                if truncated:
                    break
            successes.append(ever)
            if i < FIXTURE_EPISODES:
                fixtures.append({"episode": i, "seed": BASE_SEED + i, "actions": actions,
                                 "hand_pos": hand, "obj_pos": obj, "success": success,
                                 "final_obs": floats(obs)})
        ledger = {"task": env_name, "rsim_task": rsim_name, "scene": scene_file(env),
                  "benchmark_seed": BENCHMARK_SEED, "versions": versions,
                  "frame_skip": env.frame_skip, "max_path_length": env.max_path_length,
                  "action_scale": env.action_scale, "mocap_low": floats(env.mocap_low),
                  "mocap_high": floats(env.mocap_high), "entries": entries}
        text = json.dumps(ledger, indent=1) + "\n"
        (ledger_dir / f"{rsim_name}.json").write_text(text)
        (fixture_dir / f"{rsim_name}.json").write_text(json.dumps(
            {"task": env_name, "policy": policy_name, "versions": versions,
             "ledger_sha256": hashlib.sha256(text.encode()).hexdigest(),
             "episodes": fixtures}) + "\n")
        success_table["tasks"][rsim_name] = {"policy": policy_name,
                                             "successes": int(sum(successes)),
                                             "episodes": EPISODES, "per_episode": successes}
        print(f"{env_name}: {policy_name} {sum(successes)}/{EPISODES}", file=sys.stderr)
    success_file.write_text(json.dumps(success_table, indent=1) + "\n")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ledger", type=pathlib.Path, required=True)
    parser.add_argument("--fixtures", type=pathlib.Path, required=True)
    parser.add_argument("--success", type=pathlib.Path, required=True)
    args = parser.parse_args()
    run(args.ledger, args.fixtures, args.success)


if __name__ == "__main__":
    main()
