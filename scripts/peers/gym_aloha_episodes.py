"""gym-aloha's side of `rsim bench`'s speedup_vs_gym_aloha: episodes per second of the
transfer-cube task as LeRobot users run it.

    python scripts/peers/gym_aloha_episodes.py --episodes 2 --steps 400 --seed 0

The environment is gym-aloha from PyPI, made the way LeRobot's ALOHA evaluation makes it
(gym_aloha/AlohaTransferCube-v0, obs_type pixels_agent_pos, the top camera at 640x480, 400 steps).
Each step goes through a LeRobot-style loop: the observation is rebuilt as the policy's batch (the
image as float32 [1, 3, H, W] in [0, 1], agent_pos as float32 [1, 14]), the policy is called, its
action goes back to env.step. The policy holds the first observed joint positions, the same
cheap policy rsim's side runs, so both sides time the harness and not a network. dm_control
renders headless through EGL (MUJOCO_GL=egl unless already set). Prints one JSON object: the
versions, the settings and each episode's seconds (reset included).
"""

import argparse
import json
import os
import time
from importlib import metadata

os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym  # noqa: E402
import gym_aloha  # noqa: E402,F401  (registers the environments)
import numpy as np  # noqa: E402


def as_policy_batch(observation):
    """LeRobot's observation preprocessing, in NumPy: HWC uint8 -> NCHW float32 in [0, 1]."""
    image = observation["pixels"]["top"]
    return {"observation.images.top": np.ascontiguousarray(
                image.transpose(2, 0, 1)[None].astype(np.float32) / 255.0),
            "observation.state": observation["agent_pos"][None].astype(np.float32)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=2)
    parser.add_argument("--steps", type=int, default=400)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    env = gym.make("gym_aloha/AlohaTransferCube-v0", obs_type="pixels_agent_pos",
                   max_episode_steps=args.steps)
    seconds = []
    for episode in range(args.episodes):
        start = time.perf_counter()
        observation, _ = env.reset(seed=args.seed + episode)
        hold = None
        for _ in range(args.steps):
            batch = as_policy_batch(observation)
            if hold is None:
                hold = batch["observation.state"][0].copy()
            observation, _, terminated, truncated, _ = env.step(hold)
            if terminated or truncated:
                break
        seconds.append(time.perf_counter() - start)
    env.close()
    versions = {name: metadata.version(name)
                for name in ("gym-aloha", "dm-control", "mujoco", "gymnasium", "numpy")}
    print(json.dumps({"versions": versions, "mujoco_gl": os.environ["MUJOCO_GL"],
                      "steps_per_episode": args.steps,
                      "camera": {"name": "top", "width": 640, "height": 480},
                      "episode_seconds": seconds}))


if __name__ == "__main__":
    main()
