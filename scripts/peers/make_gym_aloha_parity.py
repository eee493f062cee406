"""Writes gym-aloha's own episodes for rsim's parity test (tests/embodiments/gym_aloha_parity_test.cc):
each task and seed is reset and stepped through gym-aloha's AlohaEnv, created as lerobot-eval creates it
(obs_type pixels_agent_pos), with a fixed float32 action sequence; the state after the reset and after
every step is saved, with the reward.

One folder per episode under --out (default tests/testdata/gym_aloha/parity/), NumPy files rsim reads
bit for bit: actions.npy float32 [T, 14]; qpos.npy and qvel.npy float64 [T + 1, n] (row 0: after the
reset); reward.npy float64 [T]; and meta.json (versions, seed, the stack's label).

Run it in .venv-gym-aloha-exact (bash scripts/peers/setup_exact_venv.sh: mujoco 3.17.0 as rsim,
gym-aloha installed --no-deps, off its declared mujoco < 3.9.0) for the implementation-exactness
fixtures; in .venv-peers (the stock mujoco 3.8.1 stack) with --label as_installed --out
tests/testdata/gym_aloha/as_installed to measure what users' installs do.

    MUJOCO_GL=egl .venv-gym-aloha-exact/bin/python scripts/peers/make_gym_aloha_parity.py

With --expert-actions, it also writes one episode per task whose actions are those rsim's scripted
expert sent on gym-aloha's scene for seed 1000, as `rsim collect` recorded them (the float64
/action of episode_0.hdf5, rounded to float32 as rsim's float32 action map rounds them):

    ./build/eval/rsim collect --skill act-aloha --task transfer_cube_gym_aloha --episodes 1 \
        --seed 1000 --width 128 --height 96 --out data/expert_actions_transfer_cube_gym_aloha
    (the same for insertion_gym_aloha)
    MUJOCO_GL=egl .venv-gym-aloha-exact/bin/python scripts/peers/make_gym_aloha_parity.py \
        --expert-actions data --only-expert

gym-aloha replays them open loop; on the exact stack its episode must be rsim's, success included.
The expert episodes also keep a few frames of the top camera as gym-aloha renders it (frames.npy,
uint8 [K, 480, 640, 3], the steps in meta.json), each rendered twice to measure the renderer's own
repeat noise.
"""

import argparse
import json
import math
import pathlib
from importlib import metadata

import gymnasium as gym
import numpy as np

import gym_aloha  # noqa: F401  (registers the environments)
from gym_aloha.constants import START_ARM_POSE

# (task, seed, action sequence): smooth sequences exercise the dynamics; `reach` drives the right
# gripper onto seed 1000's cube, closes it and lifts, so the reward's contact stages are exercised.
EPISODES = [("transfer_cube", 1000, "smooth"), ("transfer_cube", 1001, "smooth"),
            ("insertion", 1000, "smooth"), ("transfer_cube", 1000, "reach")]
STEPS = 400  # lerobot-eval's episode length for ALOHA (gym-aloha registers 300)


def smooth_actions(seed, steps):
    """A smooth float32 action sequence around the start pose: each arm joint a sine of its own
    period and phase (amplitude 0.3 rad), each gripper opening and closing between 0 and 1."""
    rng = np.random.default_rng(seed)
    arm = [START_ARM_POSE[i] for i in range(6)]
    base = np.array(arm + [0.5] + arm + [0.5])
    amplitude = np.array([0.3] * 6 + [0.5] + [0.3] * 6 + [0.5])
    period = rng.uniform(80, 240, size=14)
    phase = rng.uniform(0, 2 * math.pi, size=14)
    t = np.arange(steps)[:, None]
    return (base + amplitude * np.sin(2 * math.pi * t / period + phase)).astype(np.float32)


def reach_actions(steps):
    """The right arm from the start pose to a pose whose gripper meets seed 1000's cube (found by a
    search over the right arm's joints against gym-aloha's own physics), over 80 steps; then the
    gripper closes (steps 100-200) and the shoulder lifts (200-300), so rewards 1 (touch) and 2
    (lifted) occur; the left arm holds."""
    start = np.array([START_ARM_POSE[i] for i in range(6)] + [1.0]
                     + [START_ARM_POSE[i] for i in range(6)] + [1.0])
    target = start.copy()
    target[7:13] = [0.32473, 0.13866, 0.74493, 0.0, 0.49104, 0.0]
    out = np.empty((steps, 14))
    for t in range(steps):
        a = start + (target - start) * min(t / 80.0, 1.0)
        a[13] = 1.0 - min(max((t - 100) / 100.0, 0.0), 1.0)
        a[8] -= 0.4 * min(max((t - 200) / 100.0, 0.0), 1.0)
        out[t] = a
    return out.astype(np.float32)


def expert_actions(folder, task):
    """rsim's expert's actions on gym-aloha's scene for seed 1000, from `rsim collect`."""
    import h5py  # only this path needs it (exact_requirements.txt pins it)
    path = folder / f"expert_actions_{task}_gym_aloha" / "episode_0.hdf5"
    with h5py.File(path, "r") as f:
        if int(f.attrs["seed"]) != 1000:
            raise SystemExit(f"{path}: seed {f.attrs['seed']}, expected 1000")
        return np.asarray(f["action"], dtype=np.float64).astype(np.float32)


FRAME_STEPS = (0, 136)  # an expert episode's frames kept: after the reset, mid-grasp, and its last


def render_top(physics):
    """The top camera as gym-aloha's observation renders it: 480x640 through dm_control, with the
    scene's own visual settings (4x MSAA, the one shadow-casting light)."""
    return physics.render(height=480, width=640, camera_id="top")


def episode(task, seed, actions, frames=None):
    env_id = {"transfer_cube": "gym_aloha/AlohaTransferCube-v0",
              "insertion": "gym_aloha/AlohaInsertion-v0"}[task]
    env = gym.make(env_id, obs_type="pixels_agent_pos", max_episode_steps=len(actions))
    env.reset(seed=seed)
    physics = env.unwrapped._env.physics
    qpos, qvel, reward = [physics.data.qpos.copy()], [physics.data.qvel.copy()], []

    def keep_frame(step, last=False):
        if frames is not None and (step in FRAME_STEPS or last):
            first, second = render_top(physics), render_top(physics)  # twice: its own noise
            frames.append((step, first, np.abs(first.astype(int) - second.astype(int))))

    keep_frame(0)
    for action in actions:
        _, r, terminated, truncated, _ = env.step(action)
        qpos.append(physics.data.qpos.copy())
        qvel.append(physics.data.qvel.copy())
        reward.append(float(r))
        done = terminated or truncated or len(reward) == len(actions)
        keep_frame(len(reward), last=done)
        if terminated or truncated:
            break
    env.close()
    return np.array(qpos), np.array(qvel), np.array(reward, dtype=np.float64)


def main():
    root = pathlib.Path(__file__).resolve().parents[2]
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", type=pathlib.Path, default=root / "tests/testdata/gym_aloha/parity")
    parser.add_argument("--label", default="exact",
                        help="exact (mujoco 3.17.0, gym-aloha --no-deps) or as_installed")
    parser.add_argument("--only", help="write only this episode, e.g. transfer_cube_seed1000_reach")
    parser.add_argument("--expert-actions", type=pathlib.Path,
                        help="folder holding rsim collect's expert_actions_<task>_gym_aloha/")
    parser.add_argument("--only-expert", action="store_true", help="write the expert episodes only")
    args = parser.parse_args()
    versions = {d: metadata.version(d) for d in ("gym-aloha", "dm-control", "mujoco", "numpy")}
    episodes = [] if args.only_expert else list(EPISODES)
    if args.expert_actions:
        episodes += [("transfer_cube", 1000, "expert"), ("insertion", 1000, "expert")]
    for task, seed, sequence in episodes:
        name = f"{task}_seed{seed}_{sequence}"
        if args.only and name != args.only:
            continue
        if sequence == "expert":
            actions = expert_actions(args.expert_actions, task)
        elif sequence == "smooth":
            actions = smooth_actions(seed, STEPS)
        else:
            actions = reach_actions(STEPS)
        frames = [] if sequence == "expert" else None
        qpos, qvel, reward = episode(task, seed, actions, frames)
        folder = args.out / name
        folder.mkdir(parents=True, exist_ok=True)
        render = None
        if frames:
            np.save(folder / "frames.npy", np.stack([f for _, f, _ in frames]).astype(np.uint8))
            render = {"camera": "top", "width": 640, "height": 480, "steps": [k for k, _, _ in frames],
                      "repeat_max_abs_diff": int(max(d.max() for _, _, d in frames)),
                      "repeat_mean_abs_diff": float(np.mean([d.mean() for _, _, d in frames]))}
        np.save(folder / "actions.npy", actions[: len(reward)])
        np.save(folder / "qpos.npy", qpos)
        np.save(folder / "qvel.npy", qvel)
        np.save(folder / "reward.npy", reward)
        meta = {"written_by": "scripts/peers/make_gym_aloha_parity.py", "task": task, "seed": seed,
                "actions": sequence, "steps": len(reward), "label": args.label,
                "versions": versions, "max_reward": float(reward.max())}
        if render:
            meta["frames"] = render
        (folder / "meta.json").write_text(json.dumps(meta, indent=1) + "\n")
        print(f"{folder}: {len(reward)} steps, max reward {reward.max()}")


if __name__ == "__main__":
    main()
